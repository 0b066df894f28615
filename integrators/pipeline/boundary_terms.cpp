#include "integrators/pipeline/boundary_terms.h"

#include <tbb/task_arena.h>

#include <map>
#include <mutex>
#include "core/parallel.h"
#include "integrators/pixel_boundary/pixel_boundary_sampler.h"
#include "integrators/primary_boundary/primary_boundary_sampler.h"

namespace psdr {
namespace {

// Every shape's edges: a static occluder's silhouette still moves relative to a moving background.
std::vector<MeshEdge> allEdges(const Scene& scene) {
    std::vector<uint32_t> shapes(scene.shapes.size());
    for (uint32_t s = 0; s < shapes.size(); ++s) shapes[s] = s;
    return buildEdges(scene, shapes);
}

int sampleCount(int requested, const Camera& camera, int spp) {
    return requested > 0 ? requested : camera.width() * camera.height() * spp;
}

// Draws the selected boundary samples in fixed chunks (deterministic keys) and hands each to visit
// on the worker that drew it; visit(chunk, sample).
template <class Visit>
PassStatistics forEachBoundarySample(const DifferentiableScene& scene, const GradientOptions& options,
                                     const ReservoirStore* previous, const Visit& visit) {
    PassStatistics total;
    if (!scene.parameters().movesGeometry() || (!options.terms.primary && !options.terms.pixel)) return total;
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const PathSampler paths{scene.scene(), scene.tracer(), scene.lights(), previous, options.restir};
    const LightStrategy strategy = ForwardRenderer::strategy(options.method);
    const int primaryCount = options.terms.primary ? sampleCount(options.primarySamples, camera, options.spp) : 0;
    const int pixelCount = options.terms.pixel ? sampleCount(options.pixelSamples, camera, options.spp) : 0;
    const SilhouetteSampler silhouettes(scene.scene(), camera, options.terms.primary ? allEdges(scene.scene()) : std::vector<MeshEdge>{});
    const PrimaryBoundarySampler primary(paths, camera, silhouettes, options.camera, primaryCount);
    const PixelBoundarySampler pixel(paths, camera, options.camera, pixelCount);
    std::mutex mutex;
    constexpr size_t kChunk = 256;
    const size_t samples = size_t(primaryCount) + size_t(pixelCount);
    parallelFor((samples + kChunk - 1) / kChunk, [&](size_t begin, size_t end) {
        PassStatistics count;
        for (size_t chunk = begin; chunk < end; ++chunk)
            for (size_t i = chunk * kChunk; i < std::min(samples, (chunk + 1) * kChunk); ++i) {
                const std::optional<BoundarySample> b =
                    i < size_t(primaryCount)
                        ? primary.sample(uint32_t(i), options.seed, options.frame, strategy, options.ris, count)
                        : pixel.sample(uint32_t(i - size_t(primaryCount)), options.seed, options.frame, strategy, options.ris, count);
                if (b) visit(chunk, *b);
            }
        const std::lock_guard lock(mutex);
        total += count;
    });
    return total;
}

}  // namespace

PassStatistics accumulateBoundaryGradient(const DifferentiableScene& scene, const Image& adjoint,
                                          const GradientOptions& options, const ReservoirStore* previous,
                                          std::span<double> gradient) {
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene.scene(), scene.geometry(), scene.parameters(), camera};
    ad::ThreadGradients buffers(size_t(tbb::this_task_arena::max_concurrency()), scene.parameters().size());
    const PassStatistics stats = forEachBoundarySample(scene, options, previous, [&](size_t, const BoundarySample& b) {
        // Eq. 20: detach(Σ_j sign_j ∂L/∂I[q_j] · Δf / pdf) · motion(θ).
        float seed = 0.0f;
        for (int j = 0; j < 2; ++j)
            if (b.pixels[j] >= 0) seed += b.signs[j] * glm::dot(adjoint[size_t(b.pixels[j])], b.radiance);
        if (seed == 0.0f) return;
        ad::begin_path<ad::Real>();
        const ad::Real motion = b.motion<ad::Real>(scene.geometry(), ctx);
        ad::backward(motion, ad::Real(seed), buffers.local(size_t(tbb::this_task_arena::current_thread_index())));
    });
    std::vector<double> boundary(scene.parameters().size(), 0.0);
    buffers.reduce(boundary);
    for (size_t i = 0; i < boundary.size(); ++i) gradient[i] += boundary[i];
    return stats;
}

PassStatistics accumulateBoundaryDerivative(const DifferentiableScene& scene, ad::ParamIndex k,
                                            const GradientOptions& options, const ReservoirStore* previous,
                                            std::vector<glm::dvec3>& sums) {
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene.scene(), scene.geometry(), scene.parameters(), camera};
    // Deposits are kept per chunk and added in chunk order, so the image does not depend on threads.
    std::map<size_t, std::vector<std::pair<int, glm::dvec3>>> deposits;
    std::mutex mutex;
    const PassStatistics stats = forEachBoundarySample(scene, options, previous, [&](size_t chunk, const BoundarySample& b) {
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
