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
// 2.9, 20, 79 and 217 convolved at κ = 10, 100, 1000 and 10⁴ without the antithetic pairs.
#include <chrono>

#include "large_light.h"

namespace psdr::test {
namespace {

// One rotation misses the shadow's motion: measured image sum 0.36 ± 0.90 against 8.53 ± 0.95
// (−96 %); it must be more than 3σ below. The convolved sum (16 seeds) is only printed: its
// standard error, ~19, is twice the derivative; test_reparam_convolution_slow checks it.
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

// What it costs: even with both antithetic pairs, the convolved variance is far above the single
// rotation's (measured 23.4 vs 0.051).
TEST(ReparamConvolution, ConvolutionTradesBiasForVariance) {
    const Cost convolved = measureCost(convolvedOptions(), "convolved"),
               single = measureCost(singleRotationOptions(), "one rotation");
    EXPECT_GT(convolved.variance, 100.0 * single.variance);
}

// The antithetic pairs (ReparamOptions::antitheticKernels, mirroredDirections) against none, each
// alone and both (the default). Measured mean per-pixel variance: 79.1 without pairs, 30.9 with the
// means (2.56×), 52.0 with the directions (1.52×), 23.4 with both (3.38×). At equal time the gain is
// smaller, since the means cost 4 auxiliary rays more per integral and the directions one ray: over
// 256 seeds, 0.0115, 0.0161, 0.0122 and 0.0168 s per seed (1024 seeds: image-sum variance 1.85e4,
// 7.18e3, 1.24e4, 6.21e3), i.e. 1.8×, 1.4× and 2.0×. The timing is printed, not asserted.
TEST(ReparamConvolution, AntitheticPairsLowerTheVariance) {
    const Cost none = measureCost(pairedOptions(false, false), "convolved, no pairs"),
               means = measureCost(pairedOptions(true, false), "convolved, antithetic means"),
               directions = measureCost(pairedOptions(false, true), "convolved, mirrored directions"),
               both = measureCost(pairedOptions(true, true), "convolved, both pairs");
    for (const auto& [label, c] : {std::pair{"means", means}, {"directions", directions}, {"both", both}})
        std::printf("%s: %.2fx lower variance, %.2fx at equal time\n", label, none.variance / c.variance,
                    none.variance * none.seconds / (c.variance * c.seconds));
    EXPECT_GT(none.variance, 1.8 * means.variance);
    EXPECT_GT(none.variance, 1.2 * directions.variance);
    EXPECT_GT(means.variance, 1.1 * both.variance) << "the directions must add to the means";
}

}  // namespace
}  // namespace psdr::test
