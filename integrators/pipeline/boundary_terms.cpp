#include <psdr/integrators/pipeline/boundary_terms.h>

#include <mutex>
#include <psdr/core/parallel.h>
#include <psdr/integrators/pixel_boundary/pixel_boundary_sampler.h>
#include <psdr/integrators/primary_boundary/primary_boundary_sampler.h>
#include <psdr/integrators/secondary_boundary/secondary_boundary_sampler.h>

namespace psdr {
namespace {

constexpr size_t kChunk = 256;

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

}  // namespace

size_t boundaryChunks(const DifferentiableScene& scene, const GradientOptions& options) {
    const GradientTerms terms = options.termsFor(scene.parameters());
    if (!scene.parameters().movesGeometry() || !terms.anyBoundary()) return 0;
    return BoundarySampleCounts(options, terms, scene.scene().cameras.at(size_t(options.camera))).chunks();
}

PassStatistics sampleBoundaries(const DifferentiableScene& scene, const GradientOptions& options,
                                ReservoirPass reservoirs, const Image* adjoint,
                                const std::function<void(size_t chunk, const BoundarySample& sample)>& visit) {
    PassStatistics total;
    if (boundaryChunks(scene, options) == 0) return total;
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
    std::mutex mutex;
    const size_t first = counts.primary, second = first + counts.pixel, samples = counts.total();
    parallelFor(counts.chunks(), [&](size_t begin, size_t end) {
        PassStatistics count;
        for (size_t chunk = begin; chunk < end; ++chunk)
            for (size_t i = chunk * kChunk; i < std::min(samples, (chunk + 1) * kChunk); ++i) {
                std::optional<BoundarySample> b;
                if (i < first) b = primary.sample(uint32_t(i), count);
                else if (i < second)
                    b = pixel.sample(uint32_t(i - first), count);
                else
                    b = secondary.sample(uint32_t(i - second), count,
                                         storeEdges ? &(*reservoirs.nextEdges)[i - second] : nullptr);
                if (b) visit(chunk, *b);
            }
        const std::lock_guard lock(mutex);
        total += count;
    });
    return total;
}

}  // namespace psdr
