#include "integrators/forward/direct_pt.h"

namespace psdr {

Color estimateDirectPT(const SurfacePoint& x1, const Vec3& wo, const LightSampler& lights, const RayTracer& tracer,
                       const Scene& scene, Sampler& lightRng, RayCount& count) {
    const float u0 = lightRng.next(), u1 = lightRng.next(), u2 = lightRng.next();
    const LightSample y = lights.sample(u0, u1, u2);
    const float pdf = lights.pdf(y);
    if (!(pdf > 0.0f)) return Color(0.0f);
    const LightContribution c = unshadowedContribution(x1, wo, lights.resolve(y), tracer, scene);
    if (c.value == Color(0.0f)) return Color(0.0f);
    ++count.rays;
    return tracer.occluded(c.shadowRay) ? Color(0.0f) : c.value / pdf;
}

}  // namespace psdr
