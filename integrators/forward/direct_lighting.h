// The pieces of the direct-illumination contribution shared by PT, RIS and ReSTIR: for a shading
// point x1 seen from direction wo and a light vertex y, the unshadowed value L_e·f_s·G (Eq. 2 / 14
// without visibility), the shadow ray that decides V, and the source density p_c(y).
#pragma once
#include <psdr/core/light_sampler.h>
#include <psdr/core/surface_point.h>
#include <psdr/geometry/ray_tracer.h>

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

// L_e·f_s·G of Eq. 2 / 14 without visibility, on float or the tape: the light's radiance L times
// its emission factor (AreaEmitter::eval; 1 for the environment), the diffuse f_s of the albedo
// at x1, and G given as its factors (cos θ0·cos θ1/r² in area measure, |cos θ1| for the
// environment; the taped contributions append their Jacobians, camera factor and sample weight).
// The forward estimate (Color) multiplies in that order. A contribution (ad::Vec3, on float or the
// tape) multiplies the scalar factors first, so that the tape records one node per factor and a
// single colour product; the two orders round differently, and each path keeps its own.
template <class C, class S, class G, class... Gs>
C unshadowedContribution(const C& radiance, const C& albedo, const S& emission, const G& geometry,
                         const Gs&... factors) {
    const C fs = DiffuseMaterial::eval(albedo);
    if constexpr (std::is_same_v<C, Color>) return radiance * emission * fs * (geometry * ... * factors);
    else
        return radiance * fs * ((emission * geometry) * ... * factors);
}

// Both surfaces one-sided for emission; the receiver diffuse and two-sided, lit only from the
// viewer's side.
LightContribution unshadowedContribution(const SurfacePoint& x1, const Vec3& wo, const LightVertex& light,
                                         const RayTracer& tracer, const Scene& scene);

}  // namespace psdr
