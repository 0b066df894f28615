#include <psdr/integrators/forward/direct_ris.h>

namespace psdr {

Reservoir<LightSample> streamingRIS(const SurfacePoint& x1, const Vec3& wo, const LightSampler& lights,
                                    const RayTracer& tracer, const Scene& scene, const RisOptions& options,
                                    Rng& lightRng, PassStatistics& count, Color& chosen) {
    Reservoir<LightSample> r;
    Ray chosenShadowRay{};
    chosen = Color(0.0f);
    for (int m = 0; m < options.candidates; ++m) {
        // Four uniforms per candidate whatever happens, so streams stay aligned across renders.
        const float u0 = lightRng.next(), u1 = lightRng.next(), u2 = lightRng.next(), uSelect = lightRng.next();
        const LightSample x = lights.sample(u0, u1, u2);
        const float pc = lights.pdf(x);
        float target = 0.0f;
        LightContribution c;
        if (pc > 0.0f) {
            c = unshadowedContribution(x1, wo, lights.resolve(x), tracer, scene);
            target = targetFunction(c.value);
            if (target > 0.0f && options.visibilityInTarget) {
                ++count.rays;
                if (tracer.occluded(c.shadowRay)) target = 0.0f;
            }
        }
        const float w = pc > 0.0f ? target / pc : 0.0f;
        if (r.update(x, w, target, uSelect)) {
            chosen = c.value;
            chosenShadowRay = c.shadowRay;
        }
    }
    r.finalize();
    if (!options.visibilityInTarget && r.W > 0.0f) {
        ++count.rays;
        if (tracer.occluded(chosenShadowRay)) chosen = Color(0.0f);
    }
    return r;
}

}  // namespace psdr
