// Fused triangle quantities of material-form estimators: the point at fixed barycentrics and the
// area normal, straight from the three vertices (one node per component, no edge-vector nodes).
#pragma once

#include <psdr/ad/traits.h>
#include <psdr/ad/vector.h>

namespace psdr::ad {

// v0·(1 − b1 − b2) + v1·b1 + v2·b2 for detached barycentrics, rounded like that expression.
// Taped: one weighted record (the weights are the partials of the unfused expression, shared by
// the three components).
template <class T>
PSDR_AD_INLINE Vec3<T> barycentric(const Vec3<T>& v0, const Vec3<T>& v1, const Vec3<T>& v2, const value_t<T>& b1,
                                   const value_t<T>& b2) {
    using V = value_t<T>;
    const V w0 = 1.f - b1 - b2;
    if constexpr (is_taped<T>) {
        const Vec3<V> p = value(v0) * w0 + value(v1) * b1 + value(v2) * b2;
        if (!(detail::ids(v0) | detail::ids(v1) | detail::ids(v2))) return Vec3<T>(p);
        auto rec = Tape<V>::local().template record<Tape<V>::kWeighted3>();
        rec.p[0] = w0, rec.p[1] = b1, rec.p[2] = b2;
        detail::put_links(rec.l, v0), detail::put_links(rec.l + 3, v1), detail::put_links(rec.l + 6, v2);
        return detail::record_outputs<T>(p, rec.commit());
    } else {
        return v0 * T(w0) + v1 * T(b1) + v2 * T(b2);
    }
}

// cross(v1 − v0, v2 − v0): twice the area times the unit normal (counter-clockwise winding),
// rounded like that expression. Taped: one area-normal record with the partials e1, e2, from
// which the sweep applies ∂/∂v1 = e2 × a, ∂/∂v2 = a × e1 and ∂/∂v0 = −(both) to the adjoint a.
template <class T>
PSDR_AD_INLINE Vec3<T> area_normal(const Vec3<T>& v0, const Vec3<T>& v1, const Vec3<T>& v2) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const Vec3<V> p0 = value(v0), p1 = value(v1), p2 = value(v2);
        const Vec3<V> e1 = p1 - p0, e2 = p2 - p0;
        const Vec3<V> n = cross(e1, e2);
        if (!(detail::ids(v0) | detail::ids(v1) | detail::ids(v2))) return Vec3<T>(n);
        auto rec = Tape<V>::local().template record<Tape<V>::kAreaNormal>();
        rec.p[0] = e1.x, rec.p[1] = e1.y, rec.p[2] = e1.z, rec.p[3] = e2.x, rec.p[4] = e2.y, rec.p[5] = e2.z;
        detail::put_links(rec.l, v0), detail::put_links(rec.l + 3, v1), detail::put_links(rec.l + 6, v2);
        return detail::record_outputs<T>(n, rec.commit());
    } else {
        return cross(v1 - v0, v2 - v0);
    }
}

}  // namespace psdr::ad
