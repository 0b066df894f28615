// The pieces of the direct-illumination contribution shared by PT, RIS and ReSTIR: for a shading
// point x1 seen from direction wo and a light vertex y, the unshadowed value L_e·f_s·G (Eq. 2 / 14
// without visibility), the shadow ray that decides V, and the source density p_c(y).
#pragma once
#include "core/light_sampler.h"
#include "core/surface_point.h"
#include "geometry/ray_tracer.h"

namespace psdr {

struct LightContribution {
    Color value{0.0f};  // L_e · f_s · G without visibility (G: area measure; environment: |cos θ1|)
    Ray shadowRay{};    // to test V(x0 <-> x1); meaningful when value > 0
};

// What a pass did, counted per tile and summed (a shared atomic per ray would cost more than the
// ray): rays traced, the time spent in spatiotemporal reuse (neighbour search and merging), and
// the samples dropped because their value was not finite.
struct PassStatistics {
    uint64_t rays = 0;
    uint64_t reuseNanoseconds = 0;
    uint64_t nonFinite = 0;

    PassStatistics& operator+=(const PassStatistics& o) {
        rays += o.rays;
        reuseNanoseconds += o.reuseNanoseconds;
        nonFinite += o.nonFinite;
        return *this;
    }
};

// Both surfaces one-sided for emission; the receiver diffuse and two-sided, lit only from the
// viewer's side.
LightContribution unshadowedContribution(const SurfacePoint& x1, const Vec3& wo, const LightVertex& light,
                                         const RayTracer& tracer, const Scene& scene);

}  // namespace psdr
