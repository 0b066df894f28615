// Baseline B.2 (RIS): streaming RIS (Algorithm 1) over M candidates from p_c with target
// p̂ = L_e·f_s·G·V (Eq. 14), or without V (Eq. 17) testing only the chosen sample. The estimate
// is f(y)·W (Eq. 6); PathSampler (path_sample.h) uses it for the light vertex.
#pragma once
#include <psdr/core/rng.h>
#include <psdr/integrators/forward/direct_lighting.h>
#include <psdr/reservoir/reservoir.h>

namespace psdr {

struct RisOptions {
    int candidates = 8;
    bool visibilityInTarget = true;  // Eq. 14 (true) or Eq. 17 (false)
    bool operator==(const RisOptions&) const = default;
};

// Scalar target from an RGB contribution (channel mean; see core/math.h average()).
inline float targetFunction(const Color& contribution) { return average(contribution); }

// Streaming RIS at x1; the returned reservoir's y, W and targetY describe the chosen light vertex.
// `chosen` receives f(y) with visibility (0 when occluded).
Reservoir<LightSample> streamingRIS(const SurfacePoint& x1, const Vec3& wo, const LightSampler& lights,
                                    const RayTracer& tracer, const Scene& scene, const RisOptions& options,
                                    Rng& lightRng, PassStatistics& count, Color& chosen);

}  // namespace psdr
