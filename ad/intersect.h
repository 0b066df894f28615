// Möller–Trumbore ray–triangle intersection written on T, so that (t, b1, b2) are
// differentiable in the ray origin, direction and the three vertices.
#pragma once

#include <psdr/ad/traits.h>
#include <psdr/ad/vector.h>

namespace psdr::ad {

// Hit point = o + t d = (1 - b1 - b2) v0 + b1 v1 + b2 v2. `hit` is false for parallel rays
// (|det| <= 1e-12), misses and t <= 0; the numbers are still finite for parallel rays (0).
template <class T>
struct TriangleHit {
    T t, b1, b2;
    mask_t<T> hit;
};

template <class T>
PSDR_AD_INLINE TriangleHit<T> intersect_triangle(const Vec3<T>& o, const Vec3<T>& d, const Vec3<T>& v0,
                                                 const Vec3<T>& v1, const Vec3<T>& v2) {
    const Vec3<T> e1 = v1 - v0, e2 = v2 - v0;
    const Vec3<T> p = cross(d, e2);
    const T det = dot(e1, p);
    const auto ok = abs(value(det)) > 1e-12f;
    const T inv = select(ok, T(1.f) / det, T(0.f));
    const Vec3<T> s = o - v0;
    const Vec3<T> q = cross(s, e1);
    TriangleHit<T> h;
    h.b1 = dot(s, p) * inv;
    h.b2 = dot(d, q) * inv;
    h.t = dot(e2, q) * inv;
    const auto b1 = value(h.b1), b2 = value(h.b2);
    h.hit = ok & (b1 >= 0.f) & (b2 >= 0.f) & (b1 + b2 <= 1.f) & (value(h.t) > 0.f);
    return h;
}

}  // namespace psdr::ad
