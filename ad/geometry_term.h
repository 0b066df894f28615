// The geometry term G = |cos θx| |cos θy| / r² between two surface points with unit normals,
// written without a square root: |nx·d| |ny·d| / (d·d)², d = y - x.
#pragma once

#include "ad/vector.h"

namespace psdr::ad {

// Coincident points (d·d = 0) give G = 0 with zero derivative rather than NaN.
template <class T>
PSDR_AD_INLINE T geometry_term(const Vec3<T>& x, const Vec3<T>& nx, const Vec3<T>& y, const Vec3<T>& ny) {
    const Vec3<T> d = y - x;
    const T r2 = dot(d, d);
    const T num = abs(dot(nx, d)) * abs(dot(ny, d));
    return select(r2 > 0.f, num / (r2 * r2), T(0.f));
}

}  // namespace psdr::ad
