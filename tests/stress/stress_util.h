// Shared checks of the numerical stress suite: run a scene through every estimator (PT, RIS,
// ReSTIR frames, derivative images, backward) and require finite images, derivatives and dL/dθ.
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <psdr/core/loss.h>
#include <psdr/integrators/pipeline/frame_sequence.h>
#include "tests/support/test_scene.h"

namespace psdr::test {

inline bool allFinite(const Image& image) {
    for (const Color& c : image.pixels())
        if (!isFinite(c)) return false;
    return true;
}

struct EstimatorRun {
    Image pt, ris, restir;   // forward images (ReSTIR: last of 3 frames)
    uint64_t nonFinite = 0;  // samples and paths dropped over all passes
};

inline RenderOptions stressOptions(Method method, int spp = 4) {
    RenderOptions o;
    o.method = method;
    o.spp = spp;
    o.ris.candidates = 4;
    o.showProgress = false;
    return o;
}

// Forward images by PT, RIS and ReSTIR (3 frames), derivative images and dL/dθ (L2 loss against
// black) for every parameter scalar of `s`; every value must be finite.
inline EstimatorRun runAllEstimators(DifferentiableScene& s, int spp = 4) {
    EstimatorRun run;
    const GradientRenderer renderer(s);
    for (Method method : {Method::PT, Method::RIS, Method::ReSTIR}) {
        SCOPED_TRACE(methodName(method));
        const RenderOptions options = stressOptions(method, spp);
        SequenceOptions sequence;
        sequence.frames = method == Method::ReSTIR ? 3 : 1;
        const SequenceResult frames = renderSequence(s, options, sequence);
        EXPECT_TRUE(allFinite(frames.last));
        run.nonFinite += frames.nonFinite;
        (method == Method::PT ? run.pt : method == Method::RIS ? run.ris : run.restir) = frames.last;

        // Every term, boundaries included, when geometry moves.
        GradientOptions gradientOptions = options;
        if (s.parameters().movesGeometry()) {
            gradientOptions.terms = GradientTerms::all();
            gradientOptions.primarySamples = gradientOptions.pixelSamples = gradientOptions.secondarySamples = 2048;
        }
        const RenderResult image = renderer.render(gradientOptions);
        const Image black(image.image.width(), image.image.height(), Color(0.0f));
        const GradientResult g =
            renderer.backward(evaluateLoss(LossType::L2, image.image, black).gradient, gradientOptions);
        for (double v : g.gradient) EXPECT_TRUE(std::isfinite(v));
        run.nonFinite += g.nonFinite;
        for (ad::ParamIndex k = 0; k < s.parameters().size();
             k += std::max<ad::ParamIndex>(1, s.parameters().size() / 4)) {
            const RenderResult d = renderer.derivativeImage(k, gradientOptions);
            EXPECT_TRUE(allFinite(d.image)) << "parameter " << k;
            run.nonFinite += d.nonFinite;
        }
    }
    return run;
}

// Mean of all pixels and channels, in double.
inline double imageMean(const Image& image) {
    const Color m = image.mean();
    return (double(m.x) + double(m.y) + double(m.z)) / 3.0;
}

}  // namespace psdr::test
