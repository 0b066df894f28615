// False-colour views of signed images (derivative images), with a colour bar that carries the
// numeric scale. Diverging: blue for negative, white for zero, red for positive, saturating at
// ±scale. One-sided, for an image of one sign: white (0) → yellow → red → dark red for positive,
// white → blue → dark blue for negative, saturating at scale (docs/cli.md).
#pragma once
#include <string>
#include <psdr/core/image.h>

namespace psdr {

enum class ColourMap { Diverging, Positive, Negative };
const char* colourMapName(ColourMap map);  // "diverging", "positive", "negative"

// The scale that saturates only the largest 1% of |channel mean| values (robust to fireflies);
// 0 for an all-zero image.
float robustSignedScale(const Image& signedImage);

// Positive when no finite channel mean is negative and one is positive, Negative the other way
// round, Diverging otherwise (both signs, or all zero).
ColourMap chooseColourMap(const Image& signedImage);

// The colour (linear RGB) of the value v under `map` saturating at scale; white when scale is not
// positive. A value of the wrong sign for a one-sided map takes the zero colour.
Color falseColour(float v, float scale, ColourMap map);

// Where the colour bar lies in a picture whose image is `width` pixels wide: the bar is appended
// below the image, and the picture is at least kMinBarWidth wide (narrower images are padded white
// on the right) so that three numbers fit.
struct ColourBarLayout {
    static constexpr int kMinBarWidth = 128;
    int width = 0;    // of the whole picture
    int height = 0;   // of the bar (the picture is image height + this)
    int font = 1;     // pixel size of the 3×5 digits
    int rampTop = 0;  // first row of the colour ramp, counted from the top of the bar
    int rampHeight = 0;
    int x0 = 0,
        x1 = 0;  // first and last column of the ramp (the lowest and the highest value; (x0 + x1) / 2 the middle one)
};
ColourBarLayout colourBarLayout(int imageWidth);

// The labels at the ends and the middle of the bar ("-0.0123", "0", "+0.0123").
std::string colourBarLabel(double value);

// The picture of a derivative image: each pixel's channel mean in false colour, blended over
// `context` (a forward image of the same size, shown as dimmed grey) when it is given, with the
// colour bar and its three labels (lowest, middle, highest value) below.
Image derivativePicture(const Image& signedImage, float scale, ColourMap map, const Image* context = nullptr);

}  // namespace psdr
