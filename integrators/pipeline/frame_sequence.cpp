#include <psdr/integrators/pipeline/frame_sequence.h>

#include <charconv>
#include <cmath>
#include <psdr/core/error.h>
#include <psdr/core/resources.h>
#include <psdr/integrators/pipeline/reservoir_history.h>

namespace psdr {

Animation parseAnimation(const std::string& text) {
    const size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0) fail("", "--animate", "expected NAME.x:DELTA (got '" + text + "')");
    Animation a;
    a.selector = text.substr(0, colon);
    const std::string number = text.substr(colon + 1);
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), a.delta);
    if (error != std::errc() || end != number.data() + number.size() || !std::isfinite(a.delta))
        fail("", "--animate", "bad step '" + number + "'");
    return a;
}

namespace {

// Runs burn-in and frames; `frame(options, reservoirs, burnIn)` renders one frame with the given
// reservoir state and returns its image (burn-in frames need only sampling). A frame that nothing
// will reuse (PT, RIS, the last frame) reads the history and writes nothing: no store, no k-d tree.
template <class Options, class Frame>
SequenceResult runSequence(DifferentiableScene& scene, Options options, const SequenceOptions& sequence,
                           const Frame& frame) {
    if (sequence.frames < 1) fail("", "--frames", "must be at least 1");
    if (sequence.burnIn < 0) fail("", "--burn-in", "must not be negative");
    std::optional<ad::ParamIndex> animated;
    if (sequence.animation) {
        animated = scene.parameters().scalarIndex(sequence.animation->selector);
        // The value of the last frame, reached as the loop reaches it: refused before any frame.
        float last = scene.parameterValues()[*animated];
        for (int f = 1; f < sequence.frames; ++f) last += sequence.animation->delta;
        scene.parameters().checkValue(*animated, last, "--animate");
    }
    if (options.method == Method::ReSTIR) scene.keepPreviousGeometry();
    const bool reuse = options.method == Method::ReSTIR;
    const bool geometryMoves = animated && scene.parameters().owner(*animated).movesGeometry();
    options.restir.weights = resolveReuseWeights(options.restir.weights, geometryMoves);

    ReservoirHistory history =
        reuse ? ReservoirHistory::forCamera(scene.scene(), options.camera, options.spp) : ReservoirHistory();
    SequenceResult result;
    std::vector<glm::dvec3> sum;
    Timer timer;
    const int total = sequence.burnIn + sequence.frames;
    for (int f = 0; f < total; ++f) {
        options.frame = uint64_t(f);
        const bool carried = reuse && f + 1 < total;
        const RenderResult r = frame(options, history, carried, f < sequence.burnIn);
        result.rays += r.rays;
        result.reuseSeconds += r.reuseSeconds;
        result.nonFinite += r.nonFinite;
        if (sequence.onFrame) sequence.onFrame();
        if (f >= sequence.burnIn) {
            if (sum.empty()) sum.assign(r.image.pixelCount(), glm::dvec3(0.0));
            for (size_t i = 0; i < sum.size(); ++i) sum[i] += glm::dvec3(r.image[i]);
            result.last = r.image;
            ++result.frames;
        }
        const bool moved = animated && f >= sequence.burnIn && f + 1 < total;
        if (moved) {
            std::vector<float> theta = scene.parameterValues();
            theta[*animated] += sequence.animation->delta;
            scene.setParameterValues(theta);
        }
        if (!carried) continue;
        Timer storeTimer;
        history.keep(0);
        // Algorithm 4 line 3 and Algorithm 6 line 5; the targets stay on the geometry the
        // reservoirs were made on, which is the previous one only when this frame moved it.
        history.update(scene.scene(), moved ? &scene.previousTracer() : nullptr);
        result.storeSeconds += storeTimer.seconds();
    }
    result.seconds = timer.seconds();
    result.mean = Image(result.last.width(), result.last.height());
    for (size_t i = 0; i < sum.size(); ++i) result.mean[i] = Color(sum[i] / double(result.frames));
    return result;
}

// The frame's reservoir state: write for the next frame when it is carried, else only read.
ReservoirPass framePass(ReservoirHistory& history, bool carried) {
    return carried ? history.pass(0) : history.reuseOnly();
}

}  // namespace

SequenceResult renderSequence(DifferentiableScene& scene, const RenderOptions& options,
                              const SequenceOptions& sequence) {
    return runSequence(scene, options, sequence,
                       [&](const RenderOptions& o, ReservoirHistory& history, bool carried, bool) {
                           return GradientRenderer(scene).render(o, framePass(history, carried));
                       });
}

SequenceResult derivativeSequence(DifferentiableScene& scene, ad::ParamIndex k, const GradientOptions& options,
                                  const SequenceOptions& sequence) {
    return runSequence(scene, options, sequence,
                       [&](const GradientOptions& o, ReservoirHistory& history, bool carried, bool burnIn) {
                           const GradientRenderer renderer(scene);
                           if (!burnIn) return renderer.derivativeImage(k, o, framePass(history, carried));
                           // Burn-in without reuse only costs time: its images are discarded.
                           return carried ? history.samplingPass(renderer, o, 0) : renderer.render(o);
                       });
}

}  // namespace psdr
