// The vMF convolution of the emitter integral (§4.2, Eq. 16-18) under a large emitter: a 4×4 light
// 0.4 above an occluder whose soft shadow the camera sees on the floor. From the floor the light
// spans up to ±70°, far above the π/4 at which ReparamOptions convolves, so every emitter integral
// is convolved with k (κ = 1000) and each light sample gets its own rotation, built from auxiliary
// rays around the kernel's mean. The control is the same estimator without the convolution: one
// rotation per emitter integral, from 4 rays spread over the light, which mostly miss the
// occluder (it covers a small part of the light), so the shadow's motion is missed (§4.3).
//
// What the convolution changes: bias for variance. Only kernels that straddle the silhouette carry
// a derivative, κ·(ω·∂Rν) ~ √κ times the integrand, with a probability ~ 1/√κ, so the variance
// grows like √κ. Measured (mean per-pixel variance, 8 spp, 12 seeds): 0.051 with one rotation,
// 2.9, 20, 79 and 217 convolved at κ = 10, 100, 1000 and 10⁴.
#include "large_light.h"

namespace psdr::test {
namespace {

// One rotation misses the shadow's motion: measured image sum 0.36 ± 0.90 against 8.53 ± 0.95
// (−96 %); it must be more than 3σ below. The convolved sum (16 seeds) is only printed: its
// standard error, ~36, is four times the derivative; test_reparam_convolution_slow checks it.
TEST(ReparamConvolution, OneRotationMissesTheShadowOfALargeLight) {
    const Sums sums = measureSums(16);
    EXPECT_LT(sums.single.sum, sums.single.reference - 3.0 * combinedError(sums.single));
}

// What it costs: the convolved variance is far above the single rotation's (measured 79 vs 0.051).
TEST(ReparamConvolution, ConvolutionTradesBiasForVariance) {
    const Case large{largeLightScene(), "occluder.translate", "occluder.translate.x", 0.05f};
    const double with = meanVariance(large, convolvedOptions(), 12), without = meanVariance(large, singleRotationOptions(), 12);
    std::printf("large light: mean per-pixel variance %.4g convolved, %.4g with one rotation\n", with, without);
    EXPECT_GT(with, 100.0 * without);
}

}  // namespace
}  // namespace psdr::test
