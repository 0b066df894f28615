#include <psdr/integrators/forward/forward_renderer.h>

#include <psdr/core/error.h>
#include <psdr/core/parallel.h>
#include <psdr/core/progress.h>
#include <psdr/core/resources.h>

namespace psdr {

Method parseMethod(const std::string& name) {
    if (name == "pt") return Method::PT;
    if (name == "ris") return Method::RIS;
    if (name == "restir") return Method::ReSTIR;
    fail("", "--method", "unknown method '" + name + "' (expected pt, ris or restir)");
}

std::string methodName(Method method) {
    switch (method) {
        case Method::PT:
            return "pt";
        case Method::RIS:
            return "ris";
        case Method::ReSTIR:
            return "restir";
    }
    return "?";
}

Color ForwardRenderer::radiance(const Camera& camera, float sx, float sy, const RenderOptions& options, Rng& lightRng,
                                PassStatistics& count) const {
    const PathSampler sampler{scene_, tracer_, lights_};
    return sampler.sample(camera, Vec2(sx, sy), options.method, options.ris, lightRng, count).radiance();
}

double filmBytes(const Camera& camera, int spp, bool storeReservoirs) {
    const double pixels = double(camera.width()) * double(camera.height());
    const double perPixel =
        double(sizeof(glm::dvec3) + sizeof(Color)) + (storeReservoirs ? double(spp) * sizeof(StoredReservoir) : 0.0);
    return pixels * perPixel;
}

std::string filmDescription(const Camera& camera, int spp) {
    return "a " + std::to_string(camera.width()) + "x" + std::to_string(camera.height()) + " film at " +
           std::to_string(spp) + " spp";
}

RenderResult ForwardRenderer::render(const RenderOptions& options, const ReservoirStore* previous, ReservoirStore* next,
                                     PathChoices* choices) const {
    if (options.camera < 0 || size_t(options.camera) >= scene_.cameras.size())
        fail(scene_.source, "camera", "camera index out of range");
    const Camera& camera = scene_.cameras[size_t(options.camera)];
    // Per-pixel double sums; each pixel is visited by one thread, in sample order.
    const size_t pixels = size_t(camera.width()) * size_t(camera.height());
    requireMemory(filmBytes(camera, options.spp, next != nullptr), scene_.source, "camera",
                  filmDescription(camera, options.spp));
    std::vector<glm::dvec3> sums(pixels, glm::dvec3(0.0));
    if (next) next->reset(pixels * size_t(options.spp));
    if (choices) choices->reset(options, pixels * size_t(options.spp));
    Timer timer;
    RenderResult result;
    const PathSampler sampler{scene_, tracer_, lights_, previous, options.restir};
    const PassStatistics stats =
        samplePaths(sampler, options, "render", [&](int x, int y, int s, const PathSample& path) {
            const size_t pixel = size_t(y) * size_t(camera.width()) + size_t(x);
            sums[pixel] += glm::dvec3(path.radiance());
            if (next) (*next)[pixel * size_t(options.spp) + size_t(s)] = path.reservoir;
            if (choices) (*choices)[pixel * size_t(options.spp) + size_t(s)] = PathChoice::of(path);
        });
    result.seconds = timer.seconds();
    result.rays = stats.rays;
    result.reuseSeconds = double(stats.reuseNanoseconds) * 1e-9;
    result.nonFinite = stats.nonFinite;
    result.image = Image(camera.width(), camera.height());
    for (size_t i = 0; i < sums.size(); ++i) result.image[i] = Color(sums[i] / double(options.spp));
    return result;
}

}  // namespace psdr
