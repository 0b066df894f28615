#include "integrators/forward/path_sample.h"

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

}  // namespace psdr
