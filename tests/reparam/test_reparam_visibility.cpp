// `--boundary reparam` (Loubet et al. 2019) against central finite differences on the scenes of
// tests/boundary: the emissive square over an emissive background (primary visibility: all the
// derivative is at the square's silhouette) and the occluder seen only through its shadow on a
// floor (secondary visibility). The references are central differences of forward renders with
// common random numbers, averaged over independent seeds so that their noise is known.
//
// The estimator is not unbiased (§4.1, §7 "Variance and bias"): a rotation only approximates how
// a silhouette moves across an integrand's support, and when no auxiliary ray hits the occluder
// the discontinuity is missed. So the tests bound the relative L1 error of the derivative image,
// Σ|mean − fd| / Σ|fd|, after subtracting the noise floor, and require the image sum to match;
// each tolerance is stated with the bias it allows. A control run without visibility derivatives
// (edge mode, interior term only) must fail the same bound, so the bound can fail.
#include <gtest/gtest.h>

#include "../support/test_scene.h"
#include "integrators/reparam/reparam_estimator.h"

namespace psdr::test {
namespace {

using nlohmann::json;

constexpr int kSize = 16;

// The derivative image of a pipeline run against the reference, in a few numbers.
struct Comparison {
    double relativeL1 = 0.0;  // Σ|mean − fd| / Σ|fd| over pixels and channels
    double noiseFloor = 0.0;  // the part of it expected from noise alone: Σ √(2/π)·σ / Σ|fd|
    double sum = 0.0, sumError = 0.0, reference = 0.0, referenceError = 0.0;  // image sums (channel 0)
};

Comparison compare(const std::vector<PixelStatistics>& estimate, const std::vector<PixelStatistics>& fd) {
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
std::vector<PixelStatistics> finiteDifferences(DifferentiableScene& s, ad::ParamIndex k, Method method, int spp, float h,
                                               int runs) {
    const std::vector<float> theta = s.parameterValues();
    const auto stats = statisticsOverRuns(runs, 9000, [&](uint64_t seed) {
        RenderOptions o;
        o.method = method;
        o.spp = spp;
        o.seed = seed;
        o.showProgress = false;
        auto at = [&](float delta) {
            std::vector<float> p = theta;
            p[k] += delta;
            s.setParameterValues(p);
            return GradientRenderer(s).render(o).image;
        };
        const Image plus = at(h), minus = at(-h);
        Image d(plus.width(), plus.height());
        for (size_t i = 0; i < d.pixelCount(); ++i) d[i] = (plus[i] - minus[i]) * (0.5f / h);
        return d;
    });
    s.setParameterValues(theta);
    return stats;
}

std::vector<PixelStatistics> pipeline(const DifferentiableScene& s, ad::ParamIndex k, GradientOptions o, int runs) {
    return statisticsOverRuns(runs, 100, [&](uint64_t seed) {
        o.seed = seed;
        o.showProgress = false;
        return GradientRenderer(s).derivativeImage(k, o).image;
    });
}

GradientOptions reparamOptions(Method method, int spp) {
    GradientOptions o;
    o.method = method;
    o.spp = spp;
    o.ris.candidates = 4;
    o.visibility = VisibilityMethod::Reparam;
    return o;
}

void print(const char* label, const Comparison& c) {
    std::printf("%s: relative L1 %.3f (noise floor %.3f), image sum %.4f ± %.4f, finite differences %.4f ± %.4f\n", label,
                c.relativeL1, c.noiseFloor, c.sum, c.sumError, c.reference, c.referenceError);
}

// A 1×1 emissive square at depth 1 in front of a 6×6 emissive background (tests/boundary).
json primaryScene() {
    return {{"camera", {{"eye", {0.1, 0.05, 5}}, {"target", {0.1, 0.05, 0}}, {"fov_y_deg", 30}, {"width", kSize}, {"height", kSize}}},
            {"shapes",
             {{{"name", "background"}, {"type", "rectangle"}, {"size", {6, 6}}, {"emitter", {{"radiance", {1.0, 1.5, 2.0}}}}},
              {{"name", "occluder"}, {"type", "rectangle"}, {"size", {1, 1}}, {"emitter", {{"radiance", {3.0, 2.0, 0.5}}}},
               {"transform", {{"translate", {0.13, -0.07, 1.0}}, {"rotate", {{"axis", {0, 0, 1}}, {"angle_deg", 20}}},
                              {"scale", {1.1, 0.9, 1.0}}}}}}}};
}

// A floor under a square light, a black occluder between them, and a camera under the occluder
// that sees only the floor and the shadow (tests/boundary/test_secondary_boundary.cpp).
json shadowScene() {
    return {{"camera", {{"eye", {0.0, 0.0, 0.45}}, {"target", {0.0, 0.0, 0.0}}, {"up", {0, 1, 0}}, {"fov_y_deg", 90},
                        {"width", kSize}, {"height", kSize}}},
            {"materials", {{"floor", {{"type", "diffuse"}, {"albedo", 0.5}}}, {"black", {{"type", "diffuse"}, {"albedo", 0.0}}}}},
            {"shapes",
             {{{"name", "floor"}, {"type", "rectangle"}, {"size", {6, 6}}, {"material", "floor"}},
              {{"name", "occluder"}, {"type", "rectangle"}, {"size", {0.4, 0.4}}, {"material", "black"},
               {"transform", {{"translate", {0.05, -0.02, 0.6}}, {"rotate", {{"axis", {0, 0, 1}}, {"angle_deg", 20}}}}}},
              {{"name", "light"}, {"type", "rectangle"}, {"size", {1.0, 1.0}}, {"emitter", {{"radiance", {4.0, 4.0, 4.0}}}},
               {"transform", {{"translate", {0.0, 0.0, 1.5}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
}

struct Case {
    json scene;
    std::string block, selector;
    float h;  // finite-difference step
};

// The reparameterised derivative image (`runs` seeds) and its control (interior term only)
// against finite differences (4 seeds × 4096 spp).
struct Measured {
    Comparison reparam, control;
};

Measured measure(const Case& c, const GradientOptions& options, int runs, const char* label) {
    TempDir dir;
    auto s = differentiableScene(dir, c.scene, {c.block});
    const ad::ParamIndex k = s->parameters().scalarIndex(c.selector);
    const auto fd = finiteDifferences(*s, k, Method::PT, 4096, c.h, 4);
    GradientOptions interiorOnly = options;
    interiorOnly.visibility = VisibilityMethod::Edge;
    interiorOnly.terms = GradientTerms{true, false, false, false};
    const Measured m{compare(pipeline(*s, k, options, runs), fd), compare(pipeline(*s, k, interiorOnly, runs), fd)};
    print(label, m.reparam);
    print("  control (interior only)", m.control);
    return m;
}

// Relative L1 error above the noise floor below `tolerance` (the control must exceed it), and the
// image sum within 5σ plus `tolerance` of the reference.
void expectWithin(const Measured& m, double tolerance, const char* label) {
    const Comparison& r = m.reparam;
    EXPECT_LT(r.relativeL1 - r.noiseFloor, tolerance) << label;
    EXPECT_GT(m.control.relativeL1 - m.control.noiseFloor, tolerance) << label << ": the bound must be able to fail";
    EXPECT_NEAR(r.sum, r.reference, 5.0 * std::hypot(r.sumError, r.referenceError) + tolerance * std::abs(r.reference)) << label;
}

const Case kPrimaryTranslation{primaryScene(), "occluder.translate", "occluder.translate.x", 0.02f};
const Case kPrimaryRotation{primaryScene(), "occluder.rotate", "occluder.rotate", 0.5f};
const Case kShadow{shadowScene(), "occluder.translate", "occluder.translate.x", 0.01f};

// Primary visibility: the pixel footprint is ~0.5° wide, so a rotation moves the silhouette inside
// it almost exactly like the square's motion; what is left is the pixels where no auxiliary ray
// (2×2 strata over a 2×2-pixel footprint) hit the square, which lose their derivative. Measured
// L1 above noise: 0.08 (translation), 0.07 (rotation); bound 0.15.
TEST(ReparamVisibility, PrimarySilhouetteTranslation) {
    expectWithin(measure(kPrimaryTranslation, reparamOptions(Method::PT, 8), 16, "primary, translate.x"), 0.15, "translate");
}

TEST(ReparamVisibility, PrimarySilhouetteRotation) {
    expectWithin(measure(kPrimaryRotation, reparamOptions(Method::PT, 8), 16, "primary, rotate"), 0.15, "rotate");
}

// Secondary visibility with 16 auxiliary rays towards the light: the occluder is found almost
// always, and the remaining bias is the rotation's approximation of the silhouette's motion over
// the light's ±18° (the angular speed of an occluder point falls as cos²φ). 128 seeds gave the
// image sum 15.21 ± 0.32 against 15.00 ± 0.28; bound 0.1 on the L1 above noise.
TEST(ReparamVisibility, ShadowOfATranslatingOccluder) {
    GradientOptions o = reparamOptions(Method::PT, 8);
    o.reparam.auxiliaryRays = 16;
    expectWithin(measure(kShadow, o, 16, "shadow, translate.x, 16 rays"), 0.1, "shadow");
}

// The shadow scene with a smooth light (§6, falloff width 0.3 of the side): its outline is no
// discontinuity, so the estimator has no outline flux term and only the occluder's silhouette is
// followed. Moving the light itself checks that nothing was lost by dropping that term.
json smoothShadowScene() {
    json scene = shadowScene();
    scene["shapes"][2]["emitter"]["smooth"] = 0.3;
    return scene;
}

TEST(ReparamVisibility, ShadowUnderASmoothEmitter) {
    GradientOptions o = reparamOptions(Method::PT, 8);
    o.reparam.auxiliaryRays = 16;
    const Case occluder{smoothShadowScene(), "occluder.translate", "occluder.translate.x", 0.01f};
    expectWithin(measure(occluder, o, 16, "smooth light, occluder translate.x, 16 rays"), 0.1, "smooth, occluder");
    const Case light{smoothShadowScene(), "light.translate", "light.translate.x", 0.01f};
    expectWithin(measure(light, o, 16, "smooth light, light translate.x, 16 rays"), 0.1, "smooth, light");
}

// With the paper's 4 rays, floor points that see only a sliver of the occluder in front of the
// light often get no ray on it (probability (1 − a)⁴ for a covered fraction a): their rotation
// follows the light and the shadow's motion is missed, so the derivative is too small — the bias
// §4.3 describes. Measured image sum 11.4 ± 0.9 against 15.0 (−24%): it must be low, by less than 40%.
TEST(ReparamVisibility, ShadowWithFourRaysMissesPartOfTheDerivative) {
    const Measured m = measure(kShadow, reparamOptions(Method::PT, 8), 16, "shadow, translate.x, 4 rays");
    EXPECT_LT(m.reparam.sum, m.reparam.reference - 3.0 * std::hypot(m.reparam.sumError, m.reparam.referenceError));
    EXPECT_GT(m.reparam.sum, 0.6 * m.reparam.reference);
}

// Variance reduction (§5): the control variate of the emitter integral (Eq. 25-26, α = the visible
// fraction of the light's auxiliary rays, independent of the weights) removes the flux through a
// light's outline where the outline is lit; the antithetic pairs of pixel-border points remove the
// flux of radiance through a pixel's border where it is the same on both sides. Mean per-pixel
// variance of the derivative image over 12 seeds, with and without each.
double meanVariance(const Case& c, const GradientOptions& o, int runs) {
    TempDir dir;
    auto s = differentiableScene(dir, c.scene, {c.block});
    const auto stats = pipeline(*s, s->parameters().scalarIndex(c.selector), o, runs);
    double sum = 0.0;
    for (const PixelStatistics& p : stats)
        for (int ch = 0; ch < 3; ++ch) sum += p.standardError[ch] * p.standardError[ch] * runs;
    return sum / double(3 * stats.size());
}

void expectLowerVariance(const Case& c, GradientOptions on, bool ReparamOptions::*flag, const char* label) {
    GradientOptions off = on;
    off.reparam.*flag = false;
    const double with = meanVariance(c, on, 12), without = meanVariance(c, off, 12);
    std::printf("%s: mean per-pixel variance %.4g without, %.4g with (%.1fx lower)\n", label, without, with, without / with);
    EXPECT_GT(without, 2.0 * with) << label;
}

TEST(ReparamVisibility, ControlVariatesLowerTheShadowVariance) {
    GradientOptions o = reparamOptions(Method::PT, 4);
    o.reparam.auxiliaryRays = 16;
    expectLowerVariance(kShadow, o, &ReparamOptions::controlVariates, "shadow, emitter control variate");
}

TEST(ReparamVisibility, PairedPixelBordersLowerThePrimaryVariance) {
    expectLowerVariance(kPrimaryTranslation, reparamOptions(Method::PT, 4), &ReparamOptions::pairedBorders,
                        "primary, paired pixel borders");
}

}  // namespace
}  // namespace psdr::test
