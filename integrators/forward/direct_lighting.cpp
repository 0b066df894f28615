#include <psdr/integrators/forward/direct_lighting.h>

namespace psdr {
namespace {

// A smooth emitter's rectangle coordinates of a point on it (corners 0, 1, 3 of makeRectangle); a
// sharp emitter does not read them.
Vec2 emitterCoordinates(const Scene& scene, const AreaEmitter& emitter, const Vec3& x) {
    if (!emitter.smooth()) return Vec2(0.0f);
    const std::vector<Vec3>& p = scene.shapes[size_t(emitter.mesh)].mesh.positions;
    return parallelogramCoordinates(x, p[0], p[1] - p[0], p[3] - p[0]);
}

}  // namespace

LightContribution unshadowedContribution(const SurfacePoint& x1, const Vec3& wo, const LightVertex& light,
                                         const RayTracer& tracer, const Scene& scene) {
    LightContribution c;
    if (!x1.material) return c;
    const float cosView = glm::dot(x1.geometricNormal, wo);
    const Vec3 offsetOrigin = x1.position + std::copysign(tracer.epsilon(), cosView) * x1.geometricNormal;
    if (light.atInfinity) {
        const Vec3& wi = light.direction;
        if (!x1.material->reflects(glm::dot(x1.geometricNormal, wi), cosView)) return c;
        const float cos1 = std::abs(glm::dot(x1.shadingNormal, wi));
        c.value = unshadowedContribution(scene.envmap->eval(wi), x1.material->albedo.eval(x1.uv), 1.0f, cos1);
        c.shadowRay = Ray{offsetOrigin, wi, 0.0f, std::numeric_limits<float>::infinity()};
        return c;
    }
    if (!light.emitter) return c;
    const Vec3 d = light.position - x1.position;
    const float r2 = glm::dot(d, d);
    if (!(r2 > 0.0f)) return c;
    const Vec3 wi = d / std::sqrt(r2);
    if (!x1.material->reflects(glm::dot(x1.geometricNormal, wi), cosView)) return c;
    const float cos0 = -glm::dot(light.normal, wi);
    const AreaEmitter& e = *light.emitter;
    const Vec2 uv = emitterCoordinates(scene, e, light.position);
    const float emission = e.eval(cos0, uv.x, uv.y);
    if (e.radiance * emission == Color(0.0f)) return c;
    const float cos1 = std::abs(glm::dot(x1.shadingNormal, wi));
    c.value = unshadowedContribution(e.radiance, x1.material->albedo.eval(x1.uv), emission, cos0 * cos1 / r2);
    c.shadowRay = tracer.segment(offsetOrigin, light.position);
    return c;
}

}  // namespace psdr
