#include "integrators/pipeline/frame_sequence.h"

#include <charconv>
#include <cmath>
#include "core/error.h"
#include "core/resources.h"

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

// The two reservoir sets carried from frame to frame (Algorithm 7: "resvr" and "edgeResvr").
struct Reservoirs {
    ReservoirStore interior;
    EdgeReservoirStore edges;
};

// Runs burn-in and frames; `frame(options, previous, next, burnIn)` renders one frame, reusing
// `previous` and filling `next`, and returns its image (burn-in frames need only sampling).
// `next` is null when nothing will reuse it (PT, RIS, the last frame): no store, no k-d tree.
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

    SequenceResult result;
    Reservoirs previous, next;
    std::vector<glm::dvec3> sum;
    Timer timer;
    const int total = sequence.burnIn + sequence.frames;
    for (int f = 0; f < total; ++f) {
        options.frame = uint64_t(f);
        const bool carried = reuse && f + 1 < total;
        const RenderResult r = frame(options, previous, carried ? &next : nullptr, f < sequence.burnIn);
        result.rays += r.rays;
        result.reuseSeconds += r.reuseSeconds;
        result.nonFinite += r.nonFinite;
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
        std::swap(previous, next);
        // updateInteriorReservoirs (Algorithm 4, line 3); their targets stay on the geometry they
        // were made on, which is the previous one only when this frame moved it.
        previous.interior.update(scene.scene(), moved ? &scene.previousTracer() : nullptr);
        previous.edges.update(scene.scene());  // updateEdgeReservoirs (Algorithm 6, line 5)
        result.storeSeconds += storeTimer.seconds();
    }
    result.seconds = timer.seconds();
    result.mean = Image(result.last.width(), result.last.height());
    for (size_t i = 0; i < sum.size(); ++i) result.mean[i] = Color(sum[i] / double(result.frames));
    return result;
}

}  // namespace

SequenceResult renderSequence(DifferentiableScene& scene, const RenderOptions& options, const SequenceOptions& sequence) {
    return runSequence(scene, options, sequence,
                       [&](const RenderOptions& o, const Reservoirs& previous, Reservoirs* next, bool) {
                           return GradientRenderer(scene).render(o, &previous.interior, next ? &next->interior : nullptr);
                       });
}

SequenceResult derivativeSequence(DifferentiableScene& scene, ad::ParamIndex k, const GradientOptions& options,
                                  const SequenceOptions& sequence) {
    return runSequence(scene, options, sequence,
                       [&](const GradientOptions& o, const Reservoirs& previous, Reservoirs* next, bool burnIn) {
                           const GradientRenderer renderer(scene);
                           ReservoirStore* nextInterior = next ? &next->interior : nullptr;
                           EdgeReservoirStore* nextEdges = next ? &next->edges : nullptr;
                           if (!burnIn)
                               return renderer.derivativeImage(k, o, &previous.interior, nextInterior, &previous.edges,
                                                               nextEdges);
                           // Burn-in fills both stores: the camera paths' reservoirs, and the edge
                           // reservoirs of a secondary-only pass (its derivative is discarded).
                           RenderResult r = renderer.render(o, &previous.interior, nextInterior);
                           if (o.terms.secondary) {
                               GradientOptions edgesOnly = o;
                               edgesOnly.terms = GradientTerms{false, false, false, true};
                               r.rays += renderer.derivativeImage(k, edgesOnly, nullptr, nullptr, &previous.edges, nextEdges).rays;
                           }
                           return r;
                       });
}

}  // namespace psdr
