// Occluder selection of the reparameterisation (Loubet et al. 2019, §4.3 and Appendix C): among
// the auxiliary rays traced inside an integrand's support, pick the one surface point whose
// motion the rotation of Eq. 19 should follow, i.e. the point most likely to lie on the occluder
// whose silhouette is the integrand's discontinuity.
#pragma once
#include <cstdint>
#include <span>

#include <psdr/core/math.h>

namespace psdr {

// A surface point found by an auxiliary ray: a material point, its position and unit geometric
// normal at θ0, and the object (shape) it belongs to.
struct AuxiliaryHit {
    uint32_t triangle = 0;
    Vec2 bary{0.0f};
    Vec3 position{0.0f};
    Vec3 normal{0.0f};
    uint32_t object = 0;
};

// Whether the tangent plane of `a` separates `origin` from b's point (Fig. 13 a-b: the plane of
// a hides b from the origin).
bool tangentPlaneHides(const Vec3& origin, const AuxiliaryHit& a, const AuxiliaryHit& b);

// Index into `hits` of the selected occluder, or -1 for no hits. The candidate pair is the two
// hits on different objects whose directions are closest (a discontinuity lies between them); the
// one whose tangent plane hides the other is the occluder. When neither or both planes hide the
// other (interpenetrating objects, Fig. 13 c-d) the nearer is taken; when every hit is on one
// object, the nearest (its silhouette, if any, is self-occlusion).
int selectOccluder(const Vec3& origin, std::span<const AuxiliaryHit> hits);

}  // namespace psdr
