// Central finite differences of the image in one scalar parameter, (I(θ + h) − I(θ − h)) / 2h,
// from two renders with the same seed (common random numbers, so noise that does not depend on θ
// cancels). The reference of `grad --fd`, the tests and the reparam benchmark.
#pragma once

#include <psdr/integrators/pipeline/gradient_renderer.h>

namespace psdr {

// The difference image, with the two renders' rays, time and dropped samples summed. The scene's
// parameters are restored afterwards.
inline RenderResult centralDifference(DifferentiableScene& scene, ad::ParamIndex k, const RenderOptions& options,
                                      double h) {
    const std::vector<float> theta = scene.parameterValues();
    auto renderAt = [&](double delta) {
        std::vector<float> p = theta;
        p[k] = float(double(theta[k]) + delta);
        scene.setParameterValues(p);
        return GradientRenderer(scene).render(options);
    };
    const RenderResult plus = renderAt(h), minus = renderAt(-h);
    scene.setParameterValues(theta);
    RenderResult d{Image(plus.image.width(), plus.image.height()), plus.rays + minus.rays, plus.seconds + minus.seconds,
                   plus.reuseSeconds + minus.reuseSeconds, plus.nonFinite + minus.nonFinite};
    const float inv = float(0.5 / h);
    for (size_t i = 0; i < d.image.pixelCount(); ++i) d.image[i] = (plus.image[i] - minus.image[i]) * inv;
    return d;
}

}  // namespace psdr
