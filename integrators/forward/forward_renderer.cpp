#include "integrators/forward/forward_renderer.h"

#include <atomic>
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

RenderResult ForwardRenderer::render(const RenderOptions& options) const {
    if (options.camera < 0 || size_t(options.camera) >= scene_.cameras.size()) fail(scene_.source, "camera", "camera index out of range");
    const Camera& camera = scene_.cameras[size_t(options.camera)];
    const int width = camera.width(), height = camera.height();
    RenderResult result;
    result.image = Image(width, height);
    std::atomic<uint64_t> rays{0};
    constexpr int kTile = 16;
    const size_t tileCount = size_t((width + kTile - 1) / kTile) * size_t((height + kTile - 1) / kTile);
    Progress progress(options.showProgress ? "render" : "", options.showProgress ? tileCount : 0);
    Timer timer;
    parallelForTiles(
        width, height, kTile,
        [&](const Tile& tile) {
            RayCount count;
            for (int y = tile.y0; y < tile.y1; ++y)
                for (int x = tile.x0; x < tile.x1; ++x) {
                    const uint64_t pixel = uint64_t(y) * uint64_t(width) + uint64_t(x);
                    glm::dvec3 sum(0.0);
                    for (int s = 0; s < options.spp; ++s) {
                        Sampler cameraRng(options.seed, kPurposeCamera, options.frame, pixel, uint64_t(s));
                        Sampler lightRng(options.seed, kPurposeLight, options.frame, pixel, uint64_t(s));
                        const float sx = float(x) + cameraRng.next(), sy = float(y) + cameraRng.next();
                        const Color L = radiance(camera, sx, sy, options, lightRng, count);
                        if (isFinite(L)) sum += glm::dvec3(L);
                    }
                    result.image(x, y) = Color(sum / double(options.spp));
                }
            rays.fetch_add(count.rays, std::memory_order_relaxed);
        },
        [&] {
            if (options.showProgress) progress.advance();
        });
    result.seconds = timer.seconds();
    result.rays = rays.load();
    return result;
}

}  // namespace psdr
