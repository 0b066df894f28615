// The geometry term G = |cos θx| |cos θy| / r² between two surface points with unit normals,
// written without a square root: |nx·d| |ny·d| / (d·d)², d = y - x. It is linear in the length
// of each normal: given an area normal instead of a unit one it includes that area factor.
#pragma once

#include <psdr/ad/triangle.h>
#include <psdr/ad/vector.h>

namespace psdr::ad {

namespace detail {
// G of primal values and its local Jacobian:
//   ∂G/∂nx = gA d,  ∂G/∂ny = gB d,  ∂G/∂y = -∂G/∂x = gA nx + gB ny - 4 G d / r²,
// with A = nx·d, B = ny·d, gA = sign(A) |B| / r⁴, gB = sign(B) |A| / r⁴ (sign(0) = 0, as abs).
// Coincident points (d·d = 0) give G = 0 with zero derivative rather than NaN.
template <class V>
struct GeometryTerm {
    Vec3<V> d;
    V r2, A, B, G;

    PSDR_AD_INLINE GeometryTerm(const Vec3<V>& x, const Vec3<V>& nx, const Vec3<V>& y, const Vec3<V>& ny)
        : d(y - x), r2(dot(d, d)), A(dot(nx, d)), B(dot(ny, d)) {
        G = select(r2 > 0.f, abs(A) * abs(B) / (r2 * r2), V{});
    }

    struct Partials {
        Vec3<V> dy;  // = -∂G/∂x
        V gA, gB;
    };
    PSDR_AD_INLINE Partials partials(const Vec3<V>& nx, const Vec3<V>& ny) const {
        const auto ok = r2 > 0.f;
        const V inv4 = select(ok, 1.f / (r2 * r2), V{});
        const V one = splat<V>(1.f);
        const V sA = select(A > 0.f, one, select(A < 0.f, -one, V{}));
        const V sB = select(B > 0.f, one, select(B < 0.f, -one, V{}));
        const V gA = sA * abs(B) * inv4, gB = sB * abs(A) * inv4;
        const V k = select(ok, -4.f * G / r2, V{});
        const Vec3<V> dy(fma(gA, nx.x, fma(gB, ny.x, k * d.x)), fma(gA, nx.y, fma(gB, ny.y, k * d.y)),
                         fma(gA, nx.z, fma(gB, ny.z, k * d.z)));
        return {dy, gA, gB};
    }
};

template <class T>
PSDR_AD_INLINE bool any_active(const Vec3<T>& v) {
    return (v.x.node | v.y.node | v.z.node) != 0;
}
}  // namespace detail

// Taped: one node with up to 12 edges (x, nx, y, ny).
template <class T>
PSDR_AD_INLINE T geometry_term(const Vec3<T>& x, const Vec3<T>& nx, const Vec3<T>& y, const Vec3<T>& ny) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const Vec3<V> vnx = value(nx), vny = value(ny);
        const detail::GeometryTerm<V> g(value(x), vnx, value(y), vny);
        if (!(detail::any_active(x) || detail::any_active(nx) || detail::any_active(y) || detail::any_active(ny)))
            return T(g.G, 0);
        const auto p = g.partials(vnx, vny);
        const Vec3<V>& d = g.d;
        return T::record_n(g.G, x.x.edge(-p.dy.x), x.y.edge(-p.dy.y), x.z.edge(-p.dy.z), y.x.edge(p.dy.x),
                           y.y.edge(p.dy.y), y.z.edge(p.dy.z), nx.x.edge(p.gA * d.x), nx.y.edge(p.gA * d.y),
                           nx.z.edge(p.gA * d.z), ny.x.edge(p.gB * d.x), ny.y.edge(p.gB * d.y), ny.z.edge(p.gB * d.z));
    } else {
        return detail::GeometryTerm<T>(x, nx, y, ny).G;
    }
}

// G(x ↔ y)·|ny| for the material point y = barycentric(v0, v1, v2, b1, b2) of a triangle with
// its area normal ny = area_normal(v0, v1, v2): the geometry term times the triangle's area
// Jacobian, as material-form estimators weight a light point. Values are rounded exactly like
// that composition. With q = gB d = ∂G/∂ny, e1 = v1 − v0, e2 = v2 − v0 and the weights
// w = (1 − b1 − b2, b1, b2): ∂/∂v0 = w0 ∂G/∂y + (e1 − e2) × q, ∂/∂v1 = b1 ∂G/∂y + e2 × q,
// ∂/∂v2 = b2 ∂G/∂y + q × e1, and ∂/∂x = −∂G/∂y, ∂/∂nx = gA d.
template <class V>
struct TriangleGeometryTerm {
    V G;
    Vec3<V> dx, dnx, dv0, dv1, dv2;  // ∂G/∂x, ∂G/∂nx, ∂G/∂v0, ∂G/∂v1, ∂G/∂v2

    PSDR_AD_INLINE TriangleGeometryTerm(const Vec3<V>& x, const Vec3<V>& nx, const Vec3<V>& v0, const Vec3<V>& v1,
                                        const Vec3<V>& v2, const V& b1, const V& b2) {
        const Vec3<V> ny = area_normal(v0, v1, v2);
        const detail::GeometryTerm<V> g(x, nx, barycentric(v0, v1, v2, b1, b2), ny);
        const auto p = g.partials(nx, ny);
        const Vec3<V> q = g.d * p.gB, e1 = v1 - v0, e2 = v2 - v0;
        const V w0 = 1.f - b1 - b2;
        G = g.G;
        dx = -p.dy;
        dnx = g.d * p.gA;
        dv0 = fma(p.dy, w0, cross(e1 - e2, q));
        dv1 = fma(p.dy, b1, cross(e2, q));
        dv2 = fma(p.dy, b2, cross(q, e1));
    }
};

// Taped: one node with up to 15 edges (x, nx, v0, v1, v2) instead of 7 nodes with 39.
template <class T>
PSDR_AD_INLINE T geometry_term(const Vec3<T>& x, const Vec3<T>& nx, const Vec3<T>& v0, const Vec3<T>& v1,
                               const Vec3<T>& v2, const value_t<T>& b1, const value_t<T>& b2) {
    if constexpr (is_taped<T>) {
        if (!(detail::any_active(x) || detail::any_active(nx) || detail::any_active(v0) || detail::any_active(v1) ||
              detail::any_active(v2)))
            return T(geometry_term(value(x), value(nx), value(v0), value(v1), value(v2), b1, b2), 0);
        const TriangleGeometryTerm<value_t<T>> g(value(x), value(nx), value(v0), value(v1), value(v2), b1, b2);
        return T::record_n(g.G, x.x.edge(g.dx.x), x.y.edge(g.dx.y), x.z.edge(g.dx.z), nx.x.edge(g.dnx.x),
                           nx.y.edge(g.dnx.y), nx.z.edge(g.dnx.z), v0.x.edge(g.dv0.x), v0.y.edge(g.dv0.y),
                           v0.z.edge(g.dv0.z), v1.x.edge(g.dv1.x), v1.y.edge(g.dv1.y), v1.z.edge(g.dv1.z),
                           v2.x.edge(g.dv2.x), v2.y.edge(g.dv2.y), v2.z.edge(g.dv2.z));
    } else {
        return geometry_term(x, nx, barycentric(v0, v1, v2, b1, b2), area_normal(v0, v1, v2));
    }
}

}  // namespace psdr::ad
