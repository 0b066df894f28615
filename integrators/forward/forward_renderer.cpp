#include "integrators/forward/forward_renderer.h"

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/resources.h"

namespace psdr {

Method parseMethod(const std::string& name) {
    if (name == "pt") return Method::PT;
    if (name == "ris") return Method::RIS;
    if (name == "restir") return Method::ReSTIR;
    fail("", "--method", "unknown method '" + name + "' (expected pt, ris or restir)");
}

std::string methodName(Method method) {
    switch (method) {
        case Method::PT: return "pt";
        case Method::RIS: return "ris";
        case Method::ReSTIR: return "restir";
    }
    return "?";
}

Color ForwardRenderer::radiance(const Camera& camera, float sx, float sy, const RenderOptions& options,
                                Sampler& lightRng, PassStatistics& count) const {
    const PathSampler sampler{scene_, tracer_, lights_};
    return sampler.sample(camera, Vec2(sx, sy), strategy(options.method), options.ris, lightRng, count).radiance();
}

ImageSampling ForwardRenderer::sampling(const RenderOptions& options, const char* label) {
    ImageSampling s;
    s.camera = options.camera;
    s.spp = options.spp;
    s.strategy = strategy(options.method);
    s.ris = options.ris;
    s.seed = options.seed;
    s.frame = options.frame;
    s.showProgress = options.showProgress;
    s.label = label;
    return s;
}

RenderResult ForwardRenderer::render(const RenderOptions& options, const ReservoirStore* previous,
                                     ReservoirStore* next) const {
    if (options.camera < 0 || size_t(options.camera) >= scene_.cameras.size())
        fail(scene_.source, "camera", "camera index out of range");
    const Camera& camera = scene_.cameras[size_t(options.camera)];
    // Per-pixel double sums; each pixel is visited by one thread, in sample order.
    const size_t pixels = size_t(camera.width()) * size_t(camera.height());
    std::vector<glm::dvec3> sums(pixels, glm::dvec3(0.0));
    if (next) *next = ReservoirStore(pixels * size_t(options.spp));
    Timer timer;
    RenderResult result;
    const PathSampler sampler{scene_, tracer_, lights_, previous, options.restir};
    const PassStatistics stats = samplePaths(sampler, sampling(options, "render"), [&](int x, int y, int s, const PathSample& path) {
        const size_t pixel = size_t(y) * size_t(camera.width()) + size_t(x);
        const Color L = path.radiance();
        if (isFinite(L)) sums[pixel] += glm::dvec3(L);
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
