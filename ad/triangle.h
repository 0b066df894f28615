// Fused triangle quantities of material-form estimators: the point at fixed barycentrics and the
// area normal, straight from the three vertices (one node per component, no edge-vector nodes).
#pragma once

#include "ad/traits.h"
#include "ad/vector.h"

namespace psdr::ad {

// v0·(1 − b1 − b2) + v1·b1 + v2·b2 for detached barycentrics, rounded like that expression.
// Taped: one node per component with edges to v0, v1, v2 (partials: the weights, exactly the
// partials of the unfused expression).
template <class T>
PSDR_AD_INLINE Vec3<T> barycentric(const Vec3<T>& v0, const Vec3<T>& v1, const Vec3<T>& v2,
                                   const value_t<T>& b1, const value_t<T>& b2) {
    using V = value_t<T>;
    const V w0 = 1.f - b1 - b2;
    if constexpr (is_taped<T>) {
        Vec3<T> r;
#pragma GCC unroll 3
        for (int i = 0; i < 3; ++i) {
            const V p = v0[i].val * w0 + v1[i].val * b1 + v2[i].val * b2;
            r[i] = T::record_n(p, v0[i].edge(w0), v1[i].edge(b1), v2[i].edge(b2));
        }
        return r;
    } else {
        return v0 * T(w0) + v1 * T(b1) + v2 * T(b2);
    }
}

// cross(v1 − v0, v2 − v0): twice the area times the unit normal (counter-clockwise winding),
// rounded like that expression. Taped: one node per component with 6 edges; with (i, j, k)
// cyclic, n_i = e1_j e2_k − e1_k e2_j has partials e2_k, −e2_j (v1_j, v1_k), −e1_k, e1_j
// (v2_j, v2_k) and v1_k − v2_k, v2_j − v1_j (v0_j, v0_k), the last two rounded once.
template <class T>
PSDR_AD_INLINE Vec3<T> area_normal(const Vec3<T>& v0, const Vec3<T>& v1, const Vec3<T>& v2) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const Vec3<V> p0 = value(v0), p1 = value(v1), p2 = value(v2);
        const Vec3<V> e1 = p1 - p0, e2 = p2 - p0;
        Vec3<T> n;
#pragma GCC unroll 3
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3, k = (i + 2) % 3;
            n[i] = T::record_n(e1[j] * e2[k] - e1[k] * e2[j], v1[j].edge(e2[k]), v1[k].edge(-e2[j]),
                               v2[j].edge(-e1[k]), v2[k].edge(e1[j]), v0[j].edge(p1[k] - p2[k]),
                               v0[k].edge(p2[j] - p1[j]));
        }
        return n;
    } else {
        return cross(v1 - v0, v2 - v0);
    }
}

}  // namespace psdr::ad
