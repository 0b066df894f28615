// The von Mises–Fisher convolution kernel of the reparameterisation (Loubet et al. 2019, §4.2,
// Eq. 16-18; the paper fixes κ = 1000): on the unit sphere, around a unit mean direction μ,
//     k(μ, ω) = κ / (2π (1 − e^{−2κ})) · exp(−κ (1 − μ·ω)),
// which integrates to 1 over ω (Eq. 17). Integrands of large support are convolved with it so
// that each inner integral has small support and one rotation can follow its discontinuity.
#pragma once

#include <algorithm>
#include <cmath>

#include "ad/ad.h"
#include "core/math.h"

namespace psdr {

// κ / (2π (1 − e^{−2κ})), with expm1 so that small κ keep their digits.
inline float vmfNormalisation(float kappa) {
    return float(double(kappa) / (2.0 * double(kPi) * -std::expm1(-2.0 * kappa)));
}

// k(mean, direction) for unit vectors, on the tape when they are. 1 − μ·ω is computed as
// |ω − μ|²/2, which keeps its digits where the kernel lives: at κ = 1e5 it is ~1e-5, below the
// resolution of a float μ·ω near 1.
template <class T>
T vmfPdf(const ad::Vec3<T>& mean, const ad::Vec3<T>& direction, float kappa) {
    using namespace psdr::ad;
    const T oneMinusCosine = 0.5f * squared_length(direction - mean);
    return vmfNormalisation(kappa) * exp(-kappa * oneMinusCosine);
}

// 1 − cos θ of a sample at angle θ from the mean, by inverting the CDF
// P(1 − cos θ ≤ x) = (1 − e^{−κx}) / (1 − e^{−2κ}):  x = −log(1 − u (1 − e^{−2κ})) / κ.
// This is w = 1 + log(u + (1 − u) e^{−2κ}) / κ with u ↔ 1 − u, written with log1p/expm1 so that it
// is finite for every u in [0, 1) and κ > 0 and exact near the mean for κ up to 1e5 and beyond.
inline float vmfOneMinusCosine(float kappa, float u) {
    const double x = -std::log1p(double(u) * std::expm1(-2.0 * kappa)) / kappa;
    return float(std::min(x, 2.0));
}

// A direction distributed as k(mean, ·) (Eq. 18: μ_i ~ k(·, ω_i)) from two uniforms in [0, 1).
inline Vec3 sampleVonMisesFisher(const Vec3& mean, float kappa, Vec2 u) {
    const float d = vmfOneMinusCosine(kappa, u.x);
    const float sinTheta = std::sqrt(d * (2.f - d));  // 1 − cos²θ = d (2 − d), no cancellation
    const float phi = 2.f * kPi * u.y;
    Vec3 t, b;
    orthonormalBasis(mean, t, b);
    return t * (sinTheta * std::cos(phi)) + b * (sinTheta * std::sin(phi)) + mean * (1.f - d);
}

// Appendix D, Eq. 34: C(μ) = ∫_H k(μ, ω) dω, the kernel's mass above the surface, as a function of
// c = μ·n. A sample at angle θ from μ has ω·n = c cos θ + √(1 − c²) sin θ cos φ, positive for the
// fraction acos(−c cos θ / (√(1 − c²) sin θ)) / π of its azimuths φ; C averages that fraction
// over θ with the midpoint rule in the CDF variable u of vmfOneMinusCosine (`steps` nodes; error
// ≤ 1/(2·steps) at c = ±1, where the fraction is a step, and much smaller elsewhere).
// C(0) = 1/2 and C(−c) = 1 − C(c); the renderer should tabulate it per κ, as the paper does.
inline float vmfHemisphereCorrection(float cosMeanNormal, float kappa, int steps = 1024) {
    const double c = cosMeanNormal, sinMeanNormal = std::sqrt(std::max(0.0, 1.0 - c * c));
    double sum = 0;
    for (int i = 0; i < steps; ++i) {
        const double d = vmfOneMinusCosine(kappa, float((i + 0.5) / steps));
        const double height = c * (1.0 - d), spread = sinMeanNormal * std::sqrt(d * (2.0 - d));
        sum += spread > 0 ? std::acos(std::clamp(-height / spread, -1.0, 1.0)) / double(kPi) : double(height > 0);
    }
    return float(sum / steps);
}

}  // namespace psdr
