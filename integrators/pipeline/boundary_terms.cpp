#include "integrators/pipeline/boundary_terms.h"

#include <tbb/task_arena.h>

#include <atomic>
#include <map>
#include <mutex>
#include "core/parallel.h"
#include "integrators/pipeline/ordered_gradients.h"
#include "integrators/pixel_boundary/pixel_boundary_sampler.h"
#include "integrators/primary_boundary/primary_boundary_sampler.h"
#include "integrators/secondary_boundary/secondary_boundary_sampler.h"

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

// Draws the selected boundary samples in fixed chunks (deterministic keys) and hands each to visit
// on the worker that drew it; visit(chunk, sample). With RIS, the secondary samples' edge
// reservoirs are written to reservoirs.nextEdges (slot = sample index) and its k-d tree is built.
template <class Visit>
PassStatistics forEachBoundarySample(const DifferentiableScene& scene, const GradientOptions& options,
                                     ReservoirPass reservoirs, const Image* adjoint,
                                     const Visit& visit) {
    PassStatistics total;
    const GradientTerms terms = options.termsFor(scene.parameters());
    if (!scene.parameters().movesGeometry() || !terms.anyBoundary()) return total;
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const PathSampler paths{scene.scene(), scene.tracer(), scene.lights(), reservoirs.previous, options.restir};
    const Method method = options.method;
    const BoundarySampleCounts counts(options, terms, camera);
    const std::span<const MeshEdge> none;
    const SilhouetteSampler silhouettes(scene.scene(), camera, terms.primary ? scene.edges() : none);
    const bool reuseEdges = method == Method::ReSTIR && reservoirs.previousEdges;
    const ShadowEdgeSampler shadowEdges(scene.scene(), terms.secondary ? scene.edges() : none,
                                        reuseEdges ? reservoirs.previousEdges : nullptr, options.edgeGuide);
    const PrimaryBoundarySampler primary(paths, camera, silhouettes, options.camera, int(counts.primary));
    const PixelBoundarySampler pixel(paths, camera, options.camera, int(counts.pixel));
    const SecondaryBoundarySampler secondary(paths, camera, shadowEdges, reuseEdges ? reservoirs.previousEdges : nullptr,
                                             adjoint, options.camera, int(counts.secondary));
    const bool storeEdges = reservoirs.nextEdges && method != Method::PT;
    if (reservoirs.nextEdges) reservoirs.nextEdges->reset(storeEdges ? counts.secondary : 0);
    std::mutex mutex;
    const size_t first = counts.primary, second = first + counts.pixel, samples = counts.total();
    parallelFor(counts.chunks(), [&](size_t begin, size_t end) {
        PassStatistics count;
        for (size_t chunk = begin; chunk < end; ++chunk)
            for (size_t i = chunk * kChunk; i < std::min(samples, (chunk + 1) * kChunk); ++i) {
                std::optional<BoundarySample> b;
                if (i < first) b = primary.sample(uint32_t(i), options.seed, options.frame, method, options.ris, count);
                else if (i < second)
                    b = pixel.sample(uint32_t(i - first), options.seed, options.frame, method, options.ris, count);
                else
                    b = secondary.sample(uint32_t(i - second), options.seed, options.frame, method, options.ris, count,
                                         storeEdges ? &(*reservoirs.nextEdges)[i - second] : nullptr);
                if (b) visit(chunk, *b);
            }
        const std::lock_guard lock(mutex);
        total += count;
    });
    if (storeEdges) reservoirs.nextEdges->update(scene.scene());
    return total;
}

}  // namespace

PassStatistics accumulateBoundaryGradient(const DifferentiableScene& scene, const Image& adjoint,
                                          const GradientOptions& options, ReservoirPass reservoirs,
                                          std::span<double> gradient) {
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene.scene(), scene.geometry(), scene.parameters(), camera};
    TileOrderedGradients gradients(scene.parameters().size(), BoundarySampleCounts(options, options.termsFor(scene.parameters()), camera).chunks(),
                                   size_t(tbb::this_task_arena::max_concurrency()));
    std::atomic<uint64_t> nonFinite{0};
    PassStatistics stats = forEachBoundarySample(scene, options, reservoirs, &adjoint, [&](size_t chunk, const BoundarySample& b) {
        // Eq. 20 / 26: detach(Σ_j sign_j ∂L/∂I[q_j] · Δf / pdf) · motion(θ).
        float seed = 0.0f;
        for (int j = 0; j < 2; ++j)
            if (b.pixels[j] >= 0) seed += b.signs[j] * glm::dot(adjoint[size_t(b.pixels[j])], b.radiance);
        if (seed == 0.0f) return;
        ad::begin_path<ad::Real>();
        const ad::Real motion = b.motion<ad::Real>(scene.geometry(), ctx);
        ad::backward(motion, ad::Real(seed));
        // A sample with a non-finite adjoint is dropped whole and counted, like interior paths.
        const ad::Tape<float>& tape = ad::Tape<float>::local();
        if (!tape.adjoints_finite()) {
            nonFinite.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        const size_t thread = size_t(tbb::this_task_arena::current_thread_index());
        tape.for_each_adjoint([&](ad::ParamIndex i, float g) { gradients.add(thread, chunk, i, g); });
    });
    stats.nonFinite += nonFinite.load();
    std::vector<double> boundary(scene.parameters().size(), 0.0);
    gradients.reduce(boundary);
    for (size_t i = 0; i < boundary.size(); ++i) gradient[i] += boundary[i];
    return stats;
}

PassStatistics accumulateBoundaryDerivative(const DifferentiableScene& scene, ad::ParamIndex k,
                                            const GradientOptions& options, ReservoirPass reservoirs,
                                            std::vector<glm::dvec3>& sums) {
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene.scene(), scene.geometry(), scene.parameters(), camera};
    // Deposits are kept per chunk and added in chunk order, so the image does not depend on threads.
    std::map<size_t, std::vector<std::pair<int, glm::dvec3>>> deposits;
    std::mutex mutex;
    const PassStatistics stats = forEachBoundarySample(scene, options, reservoirs, nullptr, [&](size_t chunk, const BoundarySample& b) {
        ad::begin_path<ad::Real>();
        const ad::Real motion = b.motion<ad::Real>(scene.geometry(), ctx);
        ad::backward(motion, ad::Real(1.0f));
        const float velocity = ad::derivative<float>(k);
        if (velocity == 0.0f || !std::isfinite(velocity)) return;
        const std::lock_guard lock(mutex);
        for (int j = 0; j < 2; ++j)
            if (b.pixels[j] >= 0) deposits[chunk].emplace_back(b.pixels[j], glm::dvec3(b.radiance) * double(b.signs[j] * velocity));
    });
    for (const auto& [chunk, list] : deposits)
        for (const auto& [pixel, value] : list) sums[size_t(pixel)] += value;
    return stats;
}

}  // namespace psdr
