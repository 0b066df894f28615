#include <psdr/integrators/pipeline/boundary_terms.h>

#include <algorithm>
#include <mutex>
#include <psdr/core/parallel.h>
#include <psdr/integrators/pixel_boundary/pixel_boundary_sampler.h>
#include <psdr/integrators/primary_boundary/primary_boundary_sampler.h>
#include <psdr/integrators/secondary_boundary/secondary_boundary_sampler.h>

namespace psdr {
namespace {

constexpr size_t kChunk = 256;
// With reservoirs to reuse, samples are drawn kWindowChunks chunks at a time in the Z order of
// where they look (film or edge point), so that successive samples read the same parts of the k-d
// trees and the reservoir stores. Without, index order costs less than computing the order.
constexpr size_t kWindowChunks = 128;

// The pass's sample counts per selected term (0 for an unselected one), in drawing order.
struct BoundarySampleCounts {
    size_t primary = 0, pixel = 0, secondary = 0;

    BoundarySampleCounts(const GradientOptions& options, const GradientTerms& t, const Camera& camera) {
        const auto count = [&](bool selected, int requested) {
            if (!selected) return size_t(0);
            return size_t(requested > 0 ? requested : camera.width() * camera.height() * options.spp);
        };
        primary = count(t.primary, options.primarySamples);
        pixel = count(t.pixel, options.pixelSamples);
        secondary = count(t.secondary, options.secondarySamples);
    }
    size_t total() const { return primary + pixel + secondary; }
    size_t chunks() const { return (total() + kChunk - 1) / kChunk; }
};

using BoundaryVisit = std::function<void(size_t chunk, const BoundarySample& sample)>;

// Samples [0, samples) drawn by draw(i, count) chunk by chunk, each chunk on one worker in index
// order, and visited as they are drawn.
template <class Draw>
PassStatistics drawInIndexOrder(size_t samples, const Draw& draw, const BoundaryVisit& visit) {
    PassStatistics total;
    std::mutex mutex;
    parallelFor((samples + kChunk - 1) / kChunk, [&](size_t begin, size_t end) {
        PassStatistics count;
        for (size_t chunk = begin; chunk < end; ++chunk)
            for (size_t i = chunk * kChunk; i < std::min(samples, (chunk + 1) * kChunk); ++i)
                if (const std::optional<BoundarySample> b = draw(i, count)) visit(chunk, *b);
        const std::lock_guard lock(mutex);
        total += count;
    });
    return total;
}

// The same samples drawn window by window in the order of orderKey(i), kept, and visited chunk by
// chunk in index order, as the sinks' sums need.
template <class Key, class Draw>
PassStatistics drawInZOrder(size_t samples, const Key& orderKey, const Draw& draw, const BoundaryVisit& visit) {
    PassStatistics total;
    std::mutex mutex;
    std::vector<std::pair<uint64_t, uint32_t>> order;
    std::vector<std::optional<BoundarySample>> drawn;
    for (size_t begin = 0; begin < samples; begin += kWindowChunks * kChunk) {
        const size_t end = std::min(samples, begin + kWindowChunks * kChunk);
        order.resize(end - begin);
        drawn.resize(end - begin);  // every entry is drawn below
        parallelFor(end - begin, [&](size_t b, size_t e) {
            for (size_t j = b; j < e; ++j) order[j] = {orderKey(begin + j), uint32_t(begin + j)};
        });
        std::sort(order.begin(), order.end());
        parallelFor(end - begin, [&](size_t b, size_t e) {
            PassStatistics count;
            for (size_t j = b; j < e; ++j) drawn[order[j].second - begin] = draw(order[j].second, count);
            const std::lock_guard lock(mutex);
            total += count;
        });
        parallelFor((end - begin + kChunk - 1) / kChunk, [&](size_t b, size_t e) {
            for (size_t chunk = begin / kChunk + b; chunk < begin / kChunk + e; ++chunk)
                for (size_t i = chunk * kChunk; i < std::min(end, (chunk + 1) * kChunk); ++i)
                    if (drawn[i - begin]) visit(chunk, *drawn[i - begin]);
        });
    }
    return total;
}

}  // namespace

size_t boundaryChunks(const DifferentiableScene& scene, const GradientOptions& options) {
    const GradientTerms terms = options.termsFor(scene.parameters());
    if (!scene.parameters().movesGeometry() || !terms.anyBoundary()) return 0;
    return BoundarySampleCounts(options, terms, scene.scene().cameras.at(size_t(options.camera))).chunks();
}

PassStatistics sampleBoundaries(const DifferentiableScene& scene, const GradientOptions& options,
                                ReservoirPass reservoirs, const Image* adjoint, const BoundaryVisit& visit) {
    if (boundaryChunks(scene, options) == 0) return {};
    const GradientTerms terms = options.termsFor(scene.parameters());
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const PathSampler paths{scene.scene(), scene.tracer(), scene.lights(), reservoirs.previous, options.restir};
    const BoundarySampleCounts counts(options, terms, camera);
    const std::span<const MeshEdge> none;
    const SilhouetteSampler silhouettes(scene.scene(), camera, terms.primary ? scene.edges() : none);
    const bool reuseEdges = options.method == Method::ReSTIR && reservoirs.previousEdges;
    const ShadowEdgeSampler shadowEdges(scene.scene(), terms.secondary ? scene.edges() : none,
                                        reuseEdges ? reservoirs.previousEdges : nullptr, options.edgeGuide);
    const PrimaryBoundarySampler primary(paths, options, camera, silhouettes, int(counts.primary));
    const PixelBoundarySampler pixel(paths, options, camera, int(counts.pixel));
    const SecondaryBoundarySampler secondary(paths, options, camera, shadowEdges,
                                             reuseEdges ? reservoirs.previousEdges : nullptr, adjoint,
                                             int(counts.secondary));
    const bool storeEdges = reservoirs.nextEdges && options.method != Method::PT;
    if (reservoirs.nextEdges) reservoirs.nextEdges->reset(storeEdges ? counts.secondary : 0);
    const size_t first = counts.primary, second = first + counts.pixel, samples = counts.total();
    // Sample i's kind in the high bits (each kind's samples stay together), its Z order below.
    const auto orderKey = [&](size_t i) {
        if (i < first) return uint64_t(primary.orderKey(uint32_t(i)));
        if (i < second) return uint64_t(1) << 32 | pixel.orderKey(uint32_t(i - first));
        return uint64_t(2) << 32 | secondary.orderKey(uint32_t(i - second));
    };
    const auto draw = [&](size_t i, PassStatistics& count) {
        if (i < first) return primary.sample(uint32_t(i), count);
        if (i < second) return pixel.sample(uint32_t(i - first), count);
        return secondary.sample(uint32_t(i - second), count,
                                storeEdges ? &(*reservoirs.nextEdges)[i - second] : nullptr);
    };
    if (!reservoirs.previous && !reuseEdges) return drawInIndexOrder(samples, draw, visit);
    return drawInZOrder(samples, orderKey, draw, visit);
}

}  // namespace psdr
