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
#include <chrono>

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

const Case kLargeLight{largeLightScene(), "occluder.translate", "occluder.translate.x", 0.05f};

// The mean per-pixel variance over 12 seeds and the seconds per seed.
struct Cost {
    double variance, seconds;
};

Cost measureCost(const GradientOptions& o, const char* label) {
    const auto start = std::chrono::steady_clock::now();
    const double variance = meanVariance(kLargeLight, o, 12);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 12.0;
    std::printf("large light, %s: mean per-pixel variance %.4g, %.3f s per seed\n", label, variance, seconds);
    return {variance, seconds};
}

// What it costs: even with antithetic means, the convolved variance is far above the single
// rotation's (measured 30.9 vs 0.051).
TEST(ReparamConvolution, ConvolutionTradesBiasForVariance) {
    const Cost convolved = measureCost(convolvedOptions(), "convolved"), single = measureCost(singleRotationOptions(), "one rotation");
    EXPECT_GT(convolved.variance, 100.0 * single.variance);
}

// The antithetic kernel means (ReparamOptions::antitheticKernels) against one mean per light
// sample: measured 2.6× lower variance (79.1 → 30.9). A pair costs 1.3× (4 more auxiliary rays per
// integral), so at equal time it gains 2.0× (256 seeds: variance of the image sum 1.84e4 → 7.0e3,
// 0.0125 → 0.0161 s per seed); the timing is printed, not asserted.
TEST(ReparamConvolution, AntitheticKernelsLowerTheVariance) {
    const Cost paired = measureCost(convolvedOptions(), "convolved, antithetic means"),
               unpaired = measureCost(unpairedOptions(), "convolved, one mean");
    std::printf("antithetic means: %.1fx lower variance, %.1fx at equal time\n", unpaired.variance / paired.variance,
                unpaired.variance * unpaired.seconds / (paired.variance * paired.seconds));
    EXPECT_GT(unpaired.variance, 1.8 * paired.variance);
}

}  // namespace
}  // namespace psdr::test
