// What the tests of `--boundary reparam` share: the reparameterised derivative image against
// central finite differences of forward renders with common random numbers, averaged over
// independent seeds so that both noises are known, and the shadow scene of tests/integrators/boundary.
#pragma once
#include <gtest/gtest.h>

#include <psdr/integrators/pipeline/central_difference.h>
#include <psdr/integrators/reparam/reparam_estimator.h>
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {

inline constexpr int kSize = 16;

// The derivative image of a pipeline run against the reference, in a few numbers.
struct Comparison {
    double relativeL1 = 0.0;  // Σ|mean − fd| / Σ|fd| over pixels and channels
    double noiseFloor = 0.0;  // the part of it expected from noise alone: Σ √(2/π)·σ / Σ|fd|
    double sum = 0.0, sumError = 0.0, reference = 0.0, referenceError = 0.0;  // image sums (channel 0)
};

inline Comparison compare(const std::vector<PixelStatistics>& estimate, const std::vector<PixelStatistics>& fd) {
    Comparison c;
    double absolute = 0.0, variance = 0.0, fdVariance = 0.0;
    for (size_t i = 0; i < fd.size(); ++i)
        for (int ch = 0; ch < 3; ++ch) {
            c.relativeL1 += std::abs(estimate[i].mean[ch] - fd[i].mean[ch]);
            c.noiseFloor += std::sqrt(2.0 / M_PI) * std::hypot(estimate[i].standardError[ch], fd[i].standardError[ch]);
            absolute += std::abs(fd[i].mean[ch]);
            if (ch > 0) continue;
            c.sum += estimate[i].mean[0];
            c.reference += fd[i].mean[0];
            variance += estimate[i].standardError[0] * estimate[i].standardError[0];
            fdVariance += fd[i].standardError[0] * fd[i].standardError[0];
        }
    c.relativeL1 /= absolute;
    c.noiseFloor /= absolute;
    c.sumError = std::sqrt(variance);
    c.referenceError = std::sqrt(fdVariance);
    return c;
}

// Central differences (I(θ+h) − I(θ−h)) / 2h with common random numbers, over `runs` seeds.
inline std::vector<PixelStatistics> finiteDifferences(DifferentiableScene& s, ad::ParamIndex k, Method method, int spp,
                                                      float h, int runs) {
    return statisticsOverRuns(runs, 9000, [&](uint64_t seed) {
        RenderOptions o;
        o.method = method;
        o.spp = spp;
        o.seed = seed;
        o.showProgress = false;
        return centralDifference(s, k, o, h).image;
    });
}

inline std::vector<PixelStatistics> pipeline(const DifferentiableScene& s, ad::ParamIndex k, GradientOptions o,
                                             int runs) {
    return statisticsOverRuns(runs, 100, [&](uint64_t seed) {
        o.seed = seed;
        o.showProgress = false;
        return GradientRenderer(s).derivativeImage(k, o).image;
    });
}

inline GradientOptions reparamOptions(Method method, int spp) {
    GradientOptions o;
    o.method = method;
    o.spp = spp;
    o.ris.candidates = 4;
    o.visibility = VisibilityMethod::Reparam;
    return o;
}

inline void print(const char* label, const Comparison& c) {
    std::printf("%s: relative L1 %.3f (noise floor %.3f), image sum %.4f ± %.4f, finite differences %.4f ± %.4f\n",
                label, c.relativeL1, c.noiseFloor, c.sum, c.sumError, c.reference, c.referenceError);
}

struct Case {
    nlohmann::json scene;
    std::string block, selector;
    float h;  // finite-difference step
};

// The reparameterised derivative image (`runs` seeds) and its control (interior term only)
// against finite differences (4 seeds × 4096 spp).
struct Measured {
    Comparison reparam, control;
};

inline Measured measure(const Case& c, const GradientOptions& options, int runs, const char* label) {
    TempDir dir;
    auto s = differentiableScene(dir, c.scene, {c.block});
    const ad::ParamIndex k = s->parameters().scalarIndex(c.selector);
    const auto fd = finiteDifferences(*s, k, Method::PT, 4096, c.h, 4);
    GradientOptions interiorOnly = options;
    interiorOnly.visibility = VisibilityMethod::Edge;
    interiorOnly.terms = GradientTerms{.interior = true};
    const Measured m{compare(pipeline(*s, k, options, runs), fd), compare(pipeline(*s, k, interiorOnly, runs), fd)};
    print(label, m.reparam);
    print("  control (interior only)", m.control);
    return m;
}

// Relative L1 error above the noise floor below `tolerance` (the control must exceed it), and the
// image sum within 5σ plus `tolerance` of the reference.
inline void expectWithin(const Measured& m, double tolerance, const char* label) {
    const Comparison& r = m.reparam;
    EXPECT_LT(r.relativeL1 - r.noiseFloor, tolerance) << label;
    EXPECT_GT(m.control.relativeL1 - m.control.noiseFloor, tolerance) << label << ": the bound must be able to fail";
    EXPECT_NEAR(r.sum, r.reference, 5.0 * std::hypot(r.sumError, r.referenceError) + tolerance * std::abs(r.reference))
        << label;
}

// Mean per-pixel variance of the derivative image over `runs` seeds.
inline double meanVariance(const Case& c, const GradientOptions& o, int runs) {
    TempDir dir;
    auto s = differentiableScene(dir, c.scene, {c.block});
    const auto stats = pipeline(*s, s->parameters().scalarIndex(c.selector), o, runs);
    double sum = 0.0;
    for (const PixelStatistics& p : stats)
        for (int ch = 0; ch < 3; ++ch) sum += p.standardError[ch] * p.standardError[ch] * runs;
    return sum / double(3 * stats.size());
}

}  // namespace psdr::test
