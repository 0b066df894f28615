// False-colour views of signed images (derivative images): blue for negative, white for zero,
// red for positive, saturating at ±scale.
#pragma once
#include "core/image.h"

namespace psdr {

// The scale that saturates only the largest 1% of |channel mean| values (robust to fireflies);
// 0 for an all-zero image.
float robustSignedScale(const Image& signedImage);

// Maps the channel mean v of each pixel to white·(1 − |v|/scale) + (red or blue)·|v|/scale
// (linear RGB, so a PNG of it shows the ramp sRGB-encoded).
Image divergingColormap(const Image& signedImage, float scale);

}  // namespace psdr
