#include "integrators/pipeline/gradient_renderer.h"

#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/resources.h"
#include "integrators/interior/interior_estimator.h"

namespace psdr {

RenderResult GradientRenderer::render(const GradientOptions& options, const ReservoirStore* previous,
                                      ReservoirStore* next) const {
    return ForwardRenderer(scene_.scene(), scene_.tracer(), scene_.lights()).render(options, previous, next);
}

GradientResult GradientRenderer::backward(const Image& adjoint, const GradientOptions& options,
                                          const ReservoirStore* previous) const {
    const Scene& scene = scene_.scene();
    const Camera& camera = scene.cameras.at(size_t(options.camera));
    if (adjoint.width() != camera.width() || adjoint.height() != camera.height())
        fail("", "adjoint", "the adjoint image size differs from the camera's film");
    const ContributionContext ctx{scene, scene_.geometry(), scene_.parameters(), camera};
    ad::ThreadGradients gradients(size_t(tbb::this_task_arena::max_concurrency()), scene_.parameters().size());
    const float perSample = 1.0f / float(options.spp);
    Timer timer;
    GradientResult result;
    const PassStatistics stats = samplePaths(PathSampler{scene, scene_.tracer(), scene_.lights(), previous, options.restir}, ForwardRenderer::sampling(options, "gradient"),
                              [&](int x, int y, int, const PathSample& path) {
                                  const Color a = adjoint(x, y) * perSample;
                                  if (a == Color(0.0f)) return;
                                  accumulateInterior(ctx, path, a,
                                                     gradients.local(size_t(tbb::this_task_arena::current_thread_index())));
                              });
    result.rays = stats.rays;
    result.gradient.assign(scene_.parameters().size(), 0.0);
    gradients.reduce(result.gradient);
    result.seconds = timer.seconds();
    return result;
}

RenderResult GradientRenderer::derivativeImage(ad::ParamIndex k, const GradientOptions& options,
                                              const ReservoirStore* previous, ReservoirStore* next) const {
    const Scene& scene = scene_.scene();
    const Camera& camera = scene.cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene, scene_.geometry(), scene_.parameters(), camera};
    const size_t pixels = size_t(camera.width()) * size_t(camera.height());
    std::vector<glm::dvec3> sums(pixels, glm::dvec3(0.0));
    if (next) *next = ReservoirStore(pixels * size_t(options.spp));
    Timer timer;
    RenderResult result;
    const PassStatistics stats = samplePaths(PathSampler{scene, scene_.tracer(), scene_.lights(), previous, options.restir}, ForwardRenderer::sampling(options, "derivative"),
                              [&](int x, int y, int s, const PathSample& path) {
                                  const size_t pixel = size_t(y) * size_t(camera.width()) + size_t(x);
                                  const Color d = interiorDerivative(ctx, path, k);
                                  if (isFinite(d)) sums[pixel] += glm::dvec3(d);
                                  if (next) (*next)[pixel * size_t(options.spp) + size_t(s)] = path.reservoir;
                              });
    result.seconds = timer.seconds();
    result.rays = stats.rays;
    result.reuseSeconds = double(stats.reuseNanoseconds) * 1e-9;
    result.image = Image(camera.width(), camera.height());
    for (size_t i = 0; i < sums.size(); ++i) result.image[i] = Color(sums[i] / double(options.spp));
    return result;
}

}  // namespace psdr
