#include "integrators/pipeline/gradient_renderer.h"

#include <tbb/task_arena.h>

#include <atomic>
#include "core/error.h"
#include "core/resources.h"
#include "integrators/interior/interior_estimator.h"
#include "integrators/pipeline/boundary_terms.h"
#include "integrators/pipeline/ordered_gradients.h"
#include "integrators/reparam/reparam_estimator.h"

namespace psdr {

bool selectGradientTerm(GradientTerms& terms, const std::string& name) {
    if (name == "interior") terms.interior = true;
    else if (name == "primary") terms.primary = true;
    else if (name == "pixel") terms.pixel = true;
    else if (name == "secondary") terms.secondary = true;
    else if (name == "all") terms = GradientTerms::all();
    else return false;
    return true;
}

namespace {

// Builds the reparameterised estimator when it is selected and something moves (otherwise the
// interior term is the whole derivative and there is no visibility to reparameterise).
void makeReparamEstimator(std::optional<ReparamEstimator>& estimator, const DifferentiableScene& scene,
                          const GradientOptions& options) {
    if (options.visibility == VisibilityMethod::Reparam && scene.parameters().movesGeometry()) estimator.emplace(scene, options);
}

}  // namespace

GradientTerms neededGradientTerms(const ParameterSet& parameters) {
    const bool moves = parameters.movesGeometry();
    return GradientTerms{.interior = true, .primary = moves, .pixel = moves, .secondary = moves};
}

RenderResult GradientRenderer::render(const RenderOptions& options, ReservoirPass reservoirs) const {
    return ForwardRenderer(scene_.scene(), scene_.tracer(), scene_.lights()).render(options, reservoirs.previous, reservoirs.next);
}

GradientResult GradientRenderer::backward(const Image& adjoint, const GradientOptions& options,
                                          ReservoirPass reservoirs) const {
    const Scene& scene = scene_.scene();
    const Camera& camera = scene.cameras.at(size_t(options.camera));
    if (adjoint.width() != camera.width() || adjoint.height() != camera.height())
        fail("", "adjoint", "the adjoint image size differs from the camera's film");
    const ContributionContext ctx{scene, scene_.geometry(), scene_.parameters(), camera};
    const size_t tilesX = size_t((camera.width() + kSampleTile - 1) / kSampleTile);
    const size_t tiles = tilesX * size_t((camera.height() + kSampleTile - 1) / kSampleTile);
    TileOrderedGradients gradients(scene_.parameters().size(), tiles, size_t(tbb::this_task_arena::max_concurrency()));
    std::atomic<uint64_t> nonFinite{0};
    const float perSample = 1.0f / float(options.spp);
    Timer timer;
    GradientResult result;
    std::optional<ReparamEstimator> reparam;
    makeReparamEstimator(reparam, scene_, options);
    const bool interior = options.termsFor(scene_.parameters()).interior;
    const PassStatistics stats = samplePaths(PathSampler{scene, scene_.tracer(), scene_.lights(), reservoirs.previous, options.restir}, ForwardRenderer::sampling(options, "gradient"),
                              [&](int x, int y, int s, const PathSample& path) {
                                  const Color a = adjoint(x, y) * perSample;
                                  if (a == Color(0.0f) || !interior) return;
                                  const size_t thread = size_t(tbb::this_task_arena::current_thread_index());
                                  const size_t tile = size_t(y / kSampleTile) * tilesX + size_t(x / kSampleTile);
                                  const auto sink = [&](ad::ParamIndex i, float g) { gradients.add(thread, tile, i, g); };
                                  if (!(reparam ? accumulateReparam(*reparam, x, y, s, path, a, sink) : accumulateInterior(ctx, path, a, sink)))
                                      nonFinite.fetch_add(1, std::memory_order_relaxed);
                              });
    result.rays = stats.rays;
    result.nonFinite = stats.nonFinite + nonFinite.load();
    result.gradient.assign(scene_.parameters().size(), 0.0);
    gradients.reduce(result.gradient);
    const PassStatistics boundary = reparam ? PassStatistics{reparam->rays()}
        : accumulateBoundaryGradient(scene_, adjoint, options, reservoirs, result.gradient);
    result.rays += boundary.rays;
    result.nonFinite += boundary.nonFinite;
    result.seconds = timer.seconds();
    return result;
}

RenderResult GradientRenderer::derivativeImage(ad::ParamIndex k, const GradientOptions& options,
                                              ReservoirPass reservoirs) const {
    ReservoirStore* next = reservoirs.next;
    const Scene& scene = scene_.scene();
    const Camera& camera = scene.cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene, scene_.geometry(), scene_.parameters(), camera};
    const size_t pixels = size_t(camera.width()) * size_t(camera.height());
    requireMemory(filmBytes(camera, options.spp, next != nullptr), scene.source, "camera", filmDescription(camera, options.spp));
    std::vector<glm::dvec3> sums(pixels, glm::dvec3(0.0));
    if (next) next->reset(pixels * size_t(options.spp));
    std::atomic<uint64_t> nonFinite{0};
    Timer timer;
    RenderResult result;
    std::optional<ReparamEstimator> reparam;
    makeReparamEstimator(reparam, scene_, options);
    const bool interior = options.termsFor(scene_.parameters()).interior;
    // The camera paths are needed for the interior term and for this step's reservoirs.
    const PassStatistics stats = !interior && !next ? PassStatistics{} : samplePaths(PathSampler{scene, scene_.tracer(), scene_.lights(), reservoirs.previous, options.restir}, ForwardRenderer::sampling(options, "derivative"),
                              [&](int x, int y, int s, const PathSample& path) {
                                  const size_t pixel = size_t(y) * size_t(camera.width()) + size_t(x);
                                  const Color d = !interior ? Color(0.0f)
                                                  : reparam ? reparamDerivative(*reparam, x, y, s, path, k)
                                                            : interiorDerivative(ctx, path, k);
                                  if (isFinite(d))
                                      sums[pixel] += glm::dvec3(d);
                                  else
                                      nonFinite.fetch_add(1, std::memory_order_relaxed);
                                  if (next) (*next)[pixel * size_t(options.spp) + size_t(s)] = path.reservoir;
                              });
    result.rays = stats.rays;
    result.reuseSeconds = double(stats.reuseNanoseconds) * 1e-9;
    result.nonFinite = stats.nonFinite + nonFinite.load();
    std::vector<glm::dvec3> boundary(pixels, glm::dvec3(0.0));
    const PassStatistics boundaryStats = reparam ? PassStatistics{reparam->rays()}
        : accumulateBoundaryDerivative(scene_, k, options, reservoirs, boundary);
    result.rays += boundaryStats.rays;
    result.nonFinite += boundaryStats.nonFinite;
    result.seconds = timer.seconds();
    result.image = Image(camera.width(), camera.height());
    for (size_t i = 0; i < sums.size(); ++i) result.image[i] = Color(sums[i] / double(options.spp) + boundary[i]);
    return result;
}

}  // namespace psdr
