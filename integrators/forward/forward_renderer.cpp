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
    const Vec3 dir = camera.direction(sx, sy);
    ++count.rays;
    const std::optional<Hit> hit = tracer_.intersect(Ray{camera.eye(), dir});
    if (!hit) return scene_.envmap ? scene_.envmap->eval(dir) : Color(0.0f);
    const SurfacePoint x1 = resolveSurfacePoint(scene_, hit->triangle, hit->bary);
    const Vec3 wo = -dir;
    Color L(0.0f);
    if (x1.emitter) L += x1.emitter->emitted(glm::dot(x1.geometricNormal, wo));
    if (!x1.material) return L;
    switch (options.method) {
        case Method::PT: L += estimateDirectPT(x1, wo, lights_, tracer_, scene_, lightRng, count); break;
        case Method::RIS: L += estimateDirectRIS(x1, wo, lights_, tracer_, scene_, options.ris, lightRng, count); break;
        case Method::ReSTIR: fail("", "--method", "restir forward rendering is not available yet");
    }
    return L;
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
