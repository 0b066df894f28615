#include "integrators/forward/path_sample.h"

#include <atomic>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/surface_point.h"

namespace psdr {

PathSample PathSampler::sample(const Camera& camera, Vec2 film, LightStrategy strategy, const RisOptions& ris,
                               Sampler& lightRng, RayCount& count) const {
    PathSample path;
    path.film = film;
    path.direction = camera.direction(film.x, film.y);
    ++count.rays;
    const std::optional<Hit> hit = tracer.intersect(Ray{camera.eye(), path.direction});
    if (!hit) {
        if (scene.envmap) path.emitted = scene.envmap->eval(path.direction);
        return path;
    }
    path.hit = true;
    path.triangle = hit->triangle;
    path.bary = hit->bary;
    const SurfacePoint x1 = resolveSurfacePoint(scene, hit->triangle, hit->bary);
    const Vec3 wo = -path.direction;
    if (x1.emitter) path.emitted = x1.emitter->emitted(glm::dot(x1.geometricNormal, wo));
    if (!x1.material) return path;

    if (strategy == LightStrategy::PT) {
        const float u0 = lightRng.next(), u1 = lightRng.next(), u2 = lightRng.next();
        const LightSample y = lights.sample(u0, u1, u2);
        const float pdf = lights.pdf(y);
        if (!(pdf > 0.0f)) return path;
        const LightContribution c = unshadowedContribution(x1, wo, lights.resolve(y), tracer, scene);
        if (c.value == Color(0.0f)) return path;
        ++count.rays;
        if (tracer.occluded(c.shadowRay)) return path;
        path.lit = true;
        path.y = y;
        path.weight = 1.0f / pdf;
        path.reflected = c.value * path.weight;
        return path;
    }
    Color chosen;
    const Reservoir<LightSample> r = streamingRIS(x1, wo, lights, tracer, scene, ris, lightRng, count, chosen);
    if (r.W > 0.0f && chosen != Color(0.0f)) {
        path.lit = true;
        path.y = r.y;
        path.weight = r.W;
        path.reflected = chosen * r.W;
    }
    return path;
}

uint64_t samplePaths(const PathSampler& sampler, const ImageSampling& sampling,
                     const std::function<void(int x, int y, const PathSample& path)>& visit) {
    const Scene& scene = sampler.scene;
    if (sampling.camera < 0 || size_t(sampling.camera) >= scene.cameras.size())
        fail(scene.source, "camera", "camera index " + std::to_string(sampling.camera) + " out of range");
    const Camera& camera = scene.cameras[size_t(sampling.camera)];
    const int width = camera.width(), height = camera.height();
    constexpr int kTile = 16;
    const size_t tiles = size_t((width + kTile - 1) / kTile) * size_t((height + kTile - 1) / kTile);
    Progress progress(sampling.label, sampling.showProgress ? tiles : 0);
    std::atomic<uint64_t> rays{0};
    // Views of a multi-camera scene get their own streams: the camera index lives in the key's
    // high pixel bits.
    const uint64_t view = uint64_t(sampling.camera) << 40;
    parallelForTiles(
        width, height, kTile,
        [&](const Tile& tile) {
            RayCount count;
            for (int y = tile.y0; y < tile.y1; ++y)
                for (int x = tile.x0; x < tile.x1; ++x) {
                    const uint64_t pixel = view | (uint64_t(y) * uint64_t(width) + uint64_t(x));
                    for (int s = 0; s < sampling.spp; ++s) {
                        Sampler cameraRng(sampling.seed, kPurposeCamera, sampling.frame, pixel, uint64_t(s));
                        Sampler lightRng(sampling.seed, kPurposeLight, sampling.frame, pixel, uint64_t(s));
                        const Vec2 film(float(x) + cameraRng.next(), float(y) + cameraRng.next());
                        visit(x, y, sampler.sample(camera, film, sampling.strategy, sampling.ris, lightRng, count));
                    }
                }
            rays.fetch_add(count.rays, std::memory_order_relaxed);
        },
        [&] {
            if (sampling.showProgress) progress.advance();
        });
    return rays.load();
}

}  // namespace psdr
