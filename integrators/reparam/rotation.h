// The differentiable rotation R(ω_a → ω_b) of the reparameterisation (Loubet et al. 2019, Eq. 19):
// built with ω_a = ω_P(θ0) detached and ω_b = ω_P(θ) on the tape, it is the identity at θ0 and
// its derivative moves ω_a with the occluder point, so R·ω tracks the discontinuity (Eq. 14-15).
//
// Appendix B, Eq. 29: R = α I + [β]× + β βᵀ / (1 + α), α = ω_a·ω_b, β = ω_a × ω_b (Eq. 30).
// For unit vectors α² + |β|² = 1 and [β]×² = β βᵀ − |β|² I, so Eq. 29 equals
//     R = I + [β]× + [β]×² / (1 + α),
// which is what we evaluate. At ω_a = ω_b (bitwise) β is exactly 0 and R is exactly I, while the
// α I of the literal form would be off by the rounding of |ω|². The derivative there is
// d(R v) = dβ × v: the quadratic term has zero derivative at β = 0 and no axis is normalised.
// Both inputs must be unit vectors (ω_b normalised on the tape): off the sphere the two forms
// differ, and so would their derivatives along ω_b.
//
// ω_b = −ω_a is the formula's one singular case: the rotation is not unique (any half turn about
// an axis ⊥ ω_a) and [β]×² / (1 + α) is 0/0. The denominator is kept ≥ FLT_MIN, so the result
// is the identity there (finite, zero derivative of the quadratic term) and does *not* map ω_a onto
// ω_b: callers must not rely on it. Eq. 19 only builds R with ω_b near ω_a (equal at θ0).
#pragma once

#include <cfloat>

#include <psdr/ad/ad.h>

namespace psdr {

// A 3×3 matrix by rows, applied to column vectors.
template <class T>
struct Rotation {
    ad::Vec3<T> row[3];

    ad::Vec3<T> operator()(const ad::Vec3<T>& v) const {
        using namespace psdr::ad;
        return {dot(row[0], v), dot(row[1], v), dot(row[2], v)};
    }
};

// R with R·from = to for unit vectors `from`, `to` (Eq. 29 in the form above).
template <class T>
Rotation<T> rotationBetween(const ad::Vec3<T>& from, const ad::Vec3<T>& to) {
    using namespace psdr::ad;
    const ad::Vec3<T> b = cross(from, to);  // β = sin(angle) · axis
    // 1 + α = |ω_a + ω_b|² / 2 for unit vectors: no cancellation as ω_b approaches −ω_a, where
    // 1 + dot(ω_a, ω_b) would lose all digits.
    const T onePlusCosine = 0.5f * squared_length(from + to);
    const T k = T(1.f) / max(onePlusCosine, T(FLT_MIN));  // guarded at ω_b = −ω_a
    const T kxy = k * b.x * b.y, kxz = k * b.x * b.z, kyz = k * b.y * b.z;
    const T xx = b.x * b.x, yy = b.y * b.y, zz = b.z * b.z;
    return {{{T(1.f) - k * (yy + zz), kxy - b.z, kxz + b.y},
             {kxy + b.z, T(1.f) - k * (xx + zz), kyz - b.x},
             {kxz - b.y, kyz + b.x, T(1.f) - k * (xx + yy)}}};
}

}  // namespace psdr
