// Appendix A (differentiable sampling) for `--boundary reparam`: every sampling decision the
// estimator replays — light selection by power, a uniform point on the chosen emitter triangle, RIS
// resampling by the target p̂ — is made at θ0 with detached weights. That is unbiased because the
// reparameterised integrals are over directions (Eq. 15): the sample ν is a fixed direction, its
// density p(ν; θ0) a fixed number, and f(R ν; θ) / p(ν; θ0) is an unbiased estimate of
// ∫ f(R ν; θ) dν for every θ, whatever p (RIS included: its estimate is unbiased for any fixed
// target). No sample moves with θ, so there is no derivative of p to account for (Eq. 7), and
// no discrete choice whose threshold moves (Fig. 12). The test moves a parameter that changes all
// those densities: scaling one of two lights changes its area (the uniform point's density), its
// power (the selection probability of both lights) and the RIS target.
#include "reparam_comparison.h"

namespace psdr::test {
namespace {

// The shadow scene with a second, brighter light off to the side: selection by power then
// splits the samples between the two lights, and scaling `light` moves that split.
nlohmann::json twoLightScene() {
    nlohmann::json scene = shadowScene(kSize);
    scene["shapes"].push_back(
        {{"name", "second"},
         {"type", "rectangle"},
         {"size", {0.5, 0.5}},
         {"emitter", {{"radiance", {10.0, 10.0, 10.0}}}},
         {"transform", {{"translate", {0.9, 0.3, 1.2}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}});
    return scene;
}

const Case kScaledLight{twoLightScene(), "light.scale", "light.scale.x", 0.01f};

// Bound 0.1 on the L1 above noise, as for the shadow of a moving occluder (16 rays); PT and RIS
// against one set of finite differences. Measured: PT 37.84 ± 0.39 and RIS 37.29 ± 0.39 against
// 37.58 ± 0.18; the control (interior only, 31.7) misses the outline's and the shadow's share.
// Before the control variate's integrand was taken at θ0 (moving with R only) it subtracted α
// times the light's unshadowed derivative: 8.38 ± 0.24.
TEST(ReparamSampling, DetachedWeightsUnderAScaledLight) {
    TempDir dir;
    auto s = differentiableScene(dir, kScaledLight.scene, {kScaledLight.block});
    const ad::ParamIndex k = s->parameters().scalarIndex(kScaledLight.selector);
    const auto fd = finiteDifferences(*s, k, Method::PT, 4096, kScaledLight.h, 4);
    GradientOptions interiorOnly = reparamOptions(Method::PT, 8);
    interiorOnly.visibility = VisibilityMethod::Edge;
    interiorOnly.terms = GradientTerms{.interior = true};
    const Comparison control = compare(pipeline(*s, k, interiorOnly, 16), fd);
    print("  control (interior only)", control);
    for (const Method method : {Method::PT, Method::RIS}) {
        GradientOptions o = reparamOptions(method, 8);
        o.reparam.auxiliaryRays = 16;
        const std::string label = "scaled light, " + methodName(method);
        const Measured m{compare(pipeline(*s, k, o, 16), fd), control};
        print(label.c_str(), m.reparam);
        expectWithin(m, 0.1, label.c_str());
    }
}

}  // namespace
}  // namespace psdr::test
