// `--boundary reparam` (Loubet et al. 2019) against central finite differences on the scenes of
// tests/integrators/boundary: the emissive square over an emissive background (primary visibility: all the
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
#include "reparam_comparison.h"

namespace psdr::test {
namespace {

using nlohmann::json;

// A 1×1 emissive square at depth 1 in front of a 6×6 emissive background (tests/integrators/boundary).
json primaryScene() {
    return {
        {"camera",
         {{"eye", {0.1, 0.05, 5}}, {"target", {0.1, 0.05, 0}}, {"fov_y_deg", 30}, {"width", kSize}, {"height", kSize}}},
        {"shapes",
         {{{"name", "background"},
           {"type", "rectangle"},
           {"size", {6, 6}},
           {"emitter", {{"radiance", {1.0, 1.5, 2.0}}}}},
          {{"name", "occluder"},
           {"type", "rectangle"},
           {"size", {1, 1}},
           {"emitter", {{"radiance", {3.0, 2.0, 0.5}}}},
           {"transform",
            {{"translate", {0.13, -0.07, 1.0}},
             {"rotate", {{"axis", {0, 0, 1}}, {"angle_deg", 20}}},
             {"scale", {1.1, 0.9, 1.0}}}}}}}};
}

const Case kPrimaryTranslation{primaryScene(), "occluder.translate", "occluder.translate.x", 0.02f};
const Case kPrimaryRotation{primaryScene(), "occluder.rotate", "occluder.rotate", 0.5f};
const Case kShadow{shadowScene(kSize), "occluder.translate", "occluder.translate.x", 0.01f};

// Primary visibility: the pixel footprint is ~0.5° wide, so a rotation moves the silhouette inside
// it almost exactly like the square's motion; what is left is the pixels where no auxiliary ray
// (2×2 strata over a 2×2-pixel footprint) hit the square, which lose their derivative. Measured
// L1 above noise: 0.08 (translation), 0.07 (rotation); bound 0.15.
TEST(ReparamVisibility, PrimarySilhouetteTranslation) {
    expectWithin(measure(kPrimaryTranslation, reparamOptions(Method::PT, 8), 16, "primary, translate.x"), 0.15,
                 "translate");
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
    json scene = shadowScene(kSize);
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
void expectLowerVariance(const Case& c, GradientOptions on, bool ReparamOptions::*flag, const char* label) {
    GradientOptions off = on;
    off.reparam.*flag = false;
    const double with = meanVariance(c, on, 12), without = meanVariance(c, off, 12);
    std::printf("%s: mean per-pixel variance %.4g without, %.4g with (%.1fx lower)\n", label, without, with,
                without / with);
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
