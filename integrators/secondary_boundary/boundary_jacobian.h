// The measure change J^B of multi-directional sampling (paper Eq. 23; docs/derivations.md §3.3;
// docs/secondary-boundary.md): a secondary boundary path drawn as an edge point x_B (length
// measure) and an emitter point x0 (area measure), with x1 found by tracing from x_B away from
// x0, has density w.r.t. dA(x1)·dℓ(x0) — x1's area times arc length along the shadow boundary
// curve on the emitter — equal to its (x_B, x0) density divided by J^B:
//   J^B = ((d0 + d1)/d0) · |e − (n1·e)/(n1·ω)·ω| · (d1/d0) · sqrt(1 − (ñ·n0)²) / sqrt(1 − (ñ·n1)²)
// with d0 = |x_B − x0|, d1 = |x1 − x_B|, ω = unit(x1 − x0), e the unit edge direction, n0, n1
// unit emitter and receiver normals and ñ = unit((x_B − x0) × e).
#pragma once
#include <cmath>
#include <glm/glm.hpp>

namespace psdr {

// V is glm::vec3 or glm::dvec3 (the tests check the float version against a double-precision
// finite-difference Jacobian of the sampling map). Returns 0 for degenerate configurations
// (edge along the ray, grazing receiver).
template <class V>
typename V::value_type secondaryBoundaryJacobian(const V& xB, const V& e, const V& x0, const V& n0, const V& x1,
                                                 const V& n1) {
    using S = typename V::value_type;
    const V toEdge = xB - x0;
    const S d0 = glm::length(toEdge), d1 = glm::length(x1 - xB);
    const V w = toEdge / d0;
    const V planeNormal = glm::cross(toEdge, e);
    const S planeLength = glm::length(planeNormal);
    const S n1w = glm::dot(n1, w);
    if (!(d0 > S(0)) || !(planeLength > S(0)) || n1w == S(0)) return S(0);
    const V nt = planeNormal / planeLength;
    const S cosEmitter = glm::dot(nt, n0), cosReceiver = glm::dot(nt, n1);
    const S sinReceiver = std::sqrt(std::max(S(0), S(1) - cosReceiver * cosReceiver));
    if (!(sinReceiver > S(0))) return S(0);
    const S sinEmitter = std::sqrt(std::max(S(0), S(1) - cosEmitter * cosEmitter));
    const S stretch = glm::length(e - (glm::dot(n1, e) / n1w) * w);
    return ((d0 + d1) / d0) * stretch * (d1 / d0) * sinEmitter / sinReceiver;
}

}  // namespace psdr
