// The pinhole camera's importance factor of a surface point, the camera-side analogue of the
// geometry term: |n·(e − x)| / (f·(x − e))³ for the eye e and unit forward axis f (W_e·G/p of a
// film sample up to a constant; written without a square root).
#pragma once

#include <psdr/ad/traits.h>
#include <psdr/ad/vector.h>

namespace psdr::ad {

// Rounded exactly like that expression with t = e − x, A = n·t and depth D = −f·t. Taped: one
// node with up to 6 edges (x, n), partials ∂/∂n = sign(A) t / D³ and ∂/∂x = −sign(A) n / D³ −
// 3 (g / D) f (sign(0) = 0, as abs). A point in the eye plane (D = 0) gives inf, as the
// expression does: callers keep such points off the film.
template <class T>
PSDR_AD_INLINE T pinhole_term(const Vec3<T>& x, const Vec3<T>& n, const glm::vec3& eye, const glm::vec3& forward) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const Vec3<V> t = value(Vec3<T>(eye)) - value(x), f = value(Vec3<T>(forward)), vn = value(n);
        const V A = dot(vn, t), D = -dot(f, t);
        const V D3 = D * D * D;
        const V g = abs(A) / D3;
        if (!(x.x.node | x.y.node | x.z.node | n.x.node | n.y.node | n.z.node)) return T(g, 0);
        const V one = splat<V>(1.f);
        const V sA = select(A > 0.f, one, select(A < 0.f, -one, V{})) / D3, k = 3.f * g / D;
        return T::record_n(g, x.x.edge(-fma(sA, vn.x, k * f.x)), x.y.edge(-fma(sA, vn.y, k * f.y)),
                           x.z.edge(-fma(sA, vn.z, k * f.z)), n.x.edge(sA * t.x), n.y.edge(sA * t.y),
                           n.z.edge(sA * t.z));
    } else {
        const Vec3<T> t = Vec3<T>(eye) - x;
        const T depth = -dot(Vec3<T>(forward), t);
        return abs(dot(n, t)) / (depth * depth * depth);
    }
}

}  // namespace psdr::ad
