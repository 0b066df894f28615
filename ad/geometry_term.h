// The geometry term G = |cos θx| |cos θy| / r² between two surface points with unit normals,
// written without a square root: |nx·d| |ny·d| / (d·d)², d = y - x.
#pragma once

#include "ad/vector.h"

namespace psdr::ad {

// Coincident points (d·d = 0) give G = 0 with zero derivative rather than NaN.
// Taped: one node with up to 12 edges (x, nx, y, ny), partials
//   ∂G/∂nx = gA d,  ∂G/∂ny = gB d,  ∂G/∂y = -∂G/∂x = gA nx + gB ny - 4 G d / r²,
// with A = nx·d, B = ny·d, gA = sign(A) |B| / r⁴, gB = sign(B) |A| / r⁴ (sign(0) = 0, as abs).
template <class T>
PSDR_AD_INLINE T geometry_term(const Vec3<T>& x, const Vec3<T>& nx, const Vec3<T>& y, const Vec3<T>& ny) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const V dx = y.x.val - x.x.val, dy = y.y.val - x.y.val, dz = y.z.val - x.z.val;
        const V r2 = fma(dx, dx, fma(dy, dy, dz * dz));
        const V A = fma(nx.x.val, dx, fma(nx.y.val, dy, nx.z.val * dz));
        const V B = fma(ny.x.val, dx, fma(ny.y.val, dy, ny.z.val * dz));
        const V aA = abs(A), aB = abs(B);
        const V num = aA * aB;
        const auto ok = r2 > 0.f;
        const V G = select(ok, num / (r2 * r2), V{});
        if (!(x.x.node | x.y.node | x.z.node | nx.x.node | nx.y.node | nx.z.node | y.x.node | y.y.node |
              y.z.node | ny.x.node | ny.y.node | ny.z.node))
            return T(G, 0);
        const V inv4 = select(ok, 1.f / (r2 * r2), V{});
        const V one = splat<V>(1.f);
        const V sA = select(A > 0.f, one, select(A < 0.f, -one, V{}));
        const V sB = select(B > 0.f, one, select(B < 0.f, -one, V{}));
        const V gA = sA * aB * inv4, gB = sB * aA * inv4;
        const V k = select(ok, -4.f * G / r2, V{});
        const V px = fma(gA, nx.x.val, fma(gB, ny.x.val, k * dx));
        const V py = fma(gA, nx.y.val, fma(gB, ny.y.val, k * dy));
        const V pz = fma(gA, nx.z.val, fma(gB, ny.z.val, k * dz));
        return T::record_n(G, x.x.edge(-px), x.y.edge(-py), x.z.edge(-pz), y.x.edge(px), y.y.edge(py), y.z.edge(pz), nx.x.edge(gA * dx), nx.y.edge(gA * dy), nx.z.edge(gA * dz), ny.x.edge(gB * dx), ny.y.edge(gB * dy), ny.z.edge(gB * dz));
    } else {
        const Vec3<T> d = y - x;
        const T r2 = dot(d, d);
        const T num = abs(dot(nx, d)) * abs(dot(ny, d));
        return select(r2 > 0.f, num / (r2 * r2), T(0.f));
    }
}

}  // namespace psdr::ad
