// Baseline B.1 (PT): one light sample per camera ray from the source distribution p_c,
// estimate L_e·f_s·G·V / p_c.
#pragma once
#include "core/rng.h"
#include "integrators/forward/direct_lighting.h"

namespace psdr {

struct RayCount {
    uint64_t rays = 0;
};

Color estimateDirectPT(const SurfacePoint& x1, const Vec3& wo, const LightSampler& lights, const RayTracer& tracer,
                       const Scene& scene, Sampler& lightRng, RayCount& count);

}  // namespace psdr
