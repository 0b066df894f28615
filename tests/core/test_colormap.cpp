// core/colormap.h: the false-colour picture of a derivative image, with its colour bar, the choice
// of a one-sided map for an image of one sign, and the mapping under a fixed scale.
#include <gtest/gtest.h>

#include <psdr/core/colormap.h>

namespace psdr {
namespace {

void expectColour(const Color& a, const Color& b, const char* what) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-6f) << what << " channel " << k;
}

// A w×h image whose channel mean runs linearly along x from lo to hi.
Image gradient(int w, int h, float lo, float hi) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) image(x, y) = Color(lo + (hi - lo) * float(x) / float(w - 1));
    return image;
}

TEST(Colormap, OneSidedForAnImageOfOneSign) {
    EXPECT_EQ(chooseColourMap(gradient(4, 2, 0.0f, 1.0f)), ColourMap::Positive);
    EXPECT_EQ(chooseColourMap(gradient(4, 2, -1.0f, 0.0f)), ColourMap::Negative);
    EXPECT_EQ(chooseColourMap(gradient(4, 2, -1.0f, 1.0f)), ColourMap::Diverging);
    EXPECT_EQ(chooseColourMap(Image(4, 2)), ColourMap::Diverging);  // all zero
    Image withNan = gradient(4, 2, 0.0f, 1.0f);
    withNan(0, 0) = Color(NAN);
    EXPECT_EQ(chooseColourMap(withNan), ColourMap::Positive);  // non-finite pixels do not count
}

TEST(Colormap, TheMapsEndsAndTheScale) {
    // Diverging: white at 0, the saturated red and blue at ±scale and beyond.
    expectColour(falseColour(0.0f, 2.0f, ColourMap::Diverging), Color(1.0f), "zero");
    expectColour(falseColour(2.0f, 2.0f, ColourMap::Diverging), Color(0.8f, 0.02f, 0.02f), "+scale");
    expectColour(falseColour(5.0f, 2.0f, ColourMap::Diverging), Color(0.8f, 0.02f, 0.02f), "beyond +scale");
    expectColour(falseColour(-2.0f, 2.0f, ColourMap::Diverging), Color(0.02f, 0.1f, 0.8f), "-scale");
    // The scale divides the value: v under S is 2v under 2S.
    expectColour(falseColour(0.5f, 1.0f, ColourMap::Diverging), falseColour(1.0f, 2.0f, ColourMap::Diverging), "v/S");
    expectColour(falseColour(0.5f, 1.0f, ColourMap::Diverging), Color(0.9f, 0.51f, 0.51f), "half way");
    // One-sided: white at 0, ColorBrewer's darkest at the scale (#800026 and #08306b, sRGB).
    expectColour(falseColour(0.0f, 1.0f, ColourMap::Positive), Color(1.0f), "positive zero");
    expectColour(falseColour(1.0f, 1.0f, ColourMap::Positive),
                 Color(srgbToLinear(128 / 255.0f), 0.0f, srgbToLinear(38 / 255.0f)), "positive end");
    expectColour(falseColour(-1.0f, 1.0f, ColourMap::Negative),
                 Color(srgbToLinear(8 / 255.0f), srgbToLinear(48 / 255.0f), srgbToLinear(107 / 255.0f)),
                 "negative end");
    expectColour(falseColour(1.0f, 0.0f, ColourMap::Diverging), Color(1.0f), "no scale");
}

TEST(Colormap, ThePictureHasTheColourBarBelowTheImage) {
    for (int w : {8, 128, 300, 600}) {
        const Image image = gradient(w, 10, -3.0f, 3.0f);
        const Image picture = derivativePicture(image, 3.0f, ColourMap::Diverging);
        const ColourBarLayout bar = colourBarLayout(w);
        EXPECT_EQ(picture.width(), std::max(w, ColourBarLayout::kMinBarWidth)) << w;
        EXPECT_EQ(picture.height(), 10 + bar.height) << w;
        EXPECT_EQ(bar.font, std::max(1, bar.width / 256)) << w;
        // The image's pixels, then the ramp: blue at its left end, white in the middle, red at the right.
        expectColour(picture(0, 0), falseColour(-3.0f, 3.0f, ColourMap::Diverging), "image left");
        expectColour(picture(w - 1, 9), falseColour(3.0f, 3.0f, ColourMap::Diverging), "image right");
        const int ramp = 10 + bar.rampTop + bar.rampHeight / 2;
        expectColour(picture(bar.x0, ramp), Color(0.02f, 0.1f, 0.8f), "ramp left");
        expectColour(picture(bar.x1, ramp), Color(0.8f, 0.02f, 0.02f), "ramp right");
        expectColour(picture((bar.x0 + bar.x1) / 2, ramp), Color(1.0f), "ramp middle");
        // Ticks and digits are black, below the ramp.
        int black = 0;
        for (int y = 10 + bar.rampTop + bar.rampHeight; y < picture.height(); ++y)
            for (int x = 0; x < picture.width(); ++x) black += picture(x, y) == Color(0.0f);
        EXPECT_GT(black, 3 * 2 * bar.font * bar.font) << w;  // more than the three ticks
    }
    // One-sided: the ramp runs from white (0) to the darkest colour (scale).
    const Image picture = derivativePicture(gradient(200, 4, 0.0f, 1.0f), 0.5f, ColourMap::Positive);
    const ColourBarLayout bar = colourBarLayout(200);
    const int ramp = 4 + bar.rampTop;
    expectColour(picture(bar.x0, ramp), Color(1.0f), "one-sided left");
    expectColour(picture(bar.x1, ramp), falseColour(0.5f, 0.5f, ColourMap::Positive), "one-sided right");
    expectColour(picture(199, 0), falseColour(0.5f, 0.5f, ColourMap::Positive), "saturated beyond the scale");
}

TEST(Colormap, LabelsAndContext) {
    EXPECT_EQ(colourBarLabel(0.0), "0");
    EXPECT_EQ(colourBarLabel(0.0123), "+0.0123");
    EXPECT_EQ(colourBarLabel(-1.5e-7), "-1.5e-07");
    // With a context image, a zero derivative shows the dimmed forward image (grey), a saturated
    // one the map's colour.
    Image d(2, 1), forward(2, 1, Color(1.0f));
    d(1, 0) = Color(4.0f);
    const Image picture = derivativePicture(d, 1.0f, ColourMap::Diverging, &forward);
    expectColour(picture(0, 0), Color(srgbToLinear(0.85f)), "dimmed white");
    expectColour(picture(1, 0), Color(0.8f, 0.02f, 0.02f), "saturated");
}

}  // namespace
}  // namespace psdr
