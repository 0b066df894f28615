// The large-light scene of the convolution tests (test_reparam_convolution*.cpp): the shadow scene
// with a 4×4 light 0.4 above the occluder, and the image sums of the convolved and the
// single-rotation estimators against finite differences.
#pragma once
#include <numbers>

#include "reparam_comparison.h"

namespace psdr::test {

inline nlohmann::json largeLightScene() {
    nlohmann::json scene = shadowScene(kSize);
    scene["shapes"][2]["size"] = {4.0, 4.0};
    scene["shapes"][2]["transform"]["translate"] = {0.0, 0.0, 1.0};
    return scene;
}

// PT, 8 spp, 4 rays: the default convolves every emitter integral here (κ = 1000).
inline GradientOptions convolvedOptions() { return reparamOptions(Method::PT, 8); }

// Convolved with or without each of the antithetic pairs (ReparamOptions; both on by default).
inline GradientOptions pairedOptions(bool means, bool directions) {
    GradientOptions o = convolvedOptions();
    o.reparam.antitheticKernels = means;
    o.reparam.mirroredDirections = directions;
    return o;
}

// The same without the convolution: one rotation per emitter integral.
inline GradientOptions singleRotationOptions() {
    GradientOptions o = convolvedOptions();
    o.reparam.convolutionAngle = std::numbers::pi_v<float>;
    return o;
}

// The image sums of the convolved and the single-rotation estimators against finite differences
// (h = 0.05: the shadow is soft, its penumbra wider than the occluder, so the h² bias is small and
// the noise with common random numbers, ∝ 1/√h, is lower than at 0.01).
struct Sums {
    Comparison convolved, single;
};

inline Sums measureSums(int convolvedRuns) {
    TempDir dir;
    auto s = differentiableScene(dir, largeLightScene(), {"occluder.translate"});
    const ad::ParamIndex k = s->parameters().scalarIndex("occluder.translate.x");
    const auto fd = finiteDifferences(*s, k, Method::PT, 4096, 0.05f, 4);
    const Sums sums{compare(pipeline(*s, k, convolvedOptions(), convolvedRuns), fd),
                    compare(pipeline(*s, k, singleRotationOptions(), 16), fd)};
    print("large light, convolved (κ = 1000)", sums.convolved);
    print("large light, one rotation per integral", sums.single);
    return sums;
}

inline double combinedError(const Comparison& c) { return std::hypot(c.sumError, c.referenceError); }

}  // namespace psdr::test
