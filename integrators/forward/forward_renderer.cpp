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
                                Sampler& lightRng, RayCount& count) const {
    if (options.method == Method::ReSTIR) fail("", "--method", "restir forward rendering is not available yet");
    const PathSampler sampler{scene_, tracer_, lights_};
    return sampler.sample(camera, Vec2(sx, sy), strategy(options.method), options.ris, lightRng, count).radiance();
}

ImageSampling ForwardRenderer::sampling(const RenderOptions& options, const char* label) {
    if (options.method == Method::ReSTIR) fail("", "--method", "restir is not available yet");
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

RenderResult ForwardRenderer::render(const RenderOptions& options) const {
    if (options.camera < 0 || size_t(options.camera) >= scene_.cameras.size())
        fail(scene_.source, "camera", "camera index out of range");
    const Camera& camera = scene_.cameras[size_t(options.camera)];
    // Per-pixel double sums; each pixel is visited by one thread, in sample order.
    std::vector<glm::dvec3> sums(size_t(camera.width()) * size_t(camera.height()), glm::dvec3(0.0));
    Timer timer;
    RenderResult result;
    result.rays = samplePaths(PathSampler{scene_, tracer_, lights_}, sampling(options, "render"), [&](int x, int y, const PathSample& path) {
        const Color L = path.radiance();
        if (isFinite(L)) sums[size_t(y) * size_t(camera.width()) + size_t(x)] += glm::dvec3(L);
    });
    result.seconds = timer.seconds();
    result.image = Image(camera.width(), camera.height());
    for (size_t i = 0; i < sums.size(); ++i) result.image[i] = Color(sums[i] / double(options.spp));
    return result;
}

}  // namespace psdr
