// The von Mises–Fisher convolution kernel of the reparameterisation (Loubet et al. 2019, §4.2,
// Eq. 16-18; the paper fixes κ = 1000): on the unit sphere, around a unit mean direction μ,
//     k(μ, ω) = κ / (2π (1 − e^{−2κ})) · exp(−κ (1 − μ·ω)),
// which integrates to 1 over ω (Eq. 17). Integrands of large support are convolved with it so
// that each inner integral has small support and one rotation can follow its discontinuity.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <psdr/ad/ad.h>
#include <psdr/core/math.h>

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
// F(x) = P(1 − cos θ ≤ x) = (1 − e^{−κx}) / (1 − e^{−2κ}):  x = −log(1 − u (1 − e^{−2κ})) / κ.
// This is w = 1 + log(u + (1 − u) e^{−2κ}) / κ with u ↔ 1 − u, written with log1p/expm1 so that it
// is finite for every u in [0, 1) and κ > 0 and exact near the mean for κ up to 1e5 and beyond.
inline double vmfOneMinusCosine(double kappa, double u) {
    return std::min(-std::log1p(u * std::expm1(-2.0 * kappa)) / kappa, 2.0);
}
// F itself.
inline double vmfRadialCdf(double kappa, double oneMinusCosine) {
    return std::expm1(-kappa * oneMinusCosine) / std::expm1(-2.0 * kappa);
}

// A direction distributed as k(mean, ·) (Eq. 18: μ_i ~ k(·, ω_i)) from two uniforms in [0, 1).
inline Vec3 sampleVonMisesFisher(const Vec3& mean, float kappa, Vec2 u) {
    const float d = float(vmfOneMinusCosine(kappa, u.x));
    const float sinTheta = std::sqrt(d * (2.f - d));  // 1 − cos²θ = d (2 − d), no cancellation
    const float phi = 2.f * kPi * u.y;
    Vec3 t, b;
    orthonormalBasis(mean, t, b);
    return t * (sinTheta * std::cos(phi)) + b * (sinTheta * std::sin(phi)) + mean * (1.f - d);
}

// Appendix D, Eq. 34: C(μ) = ∫_H k(μ, ω) dω, the kernel's mass above the surface, as a function of
// c = μ·n. A sample at angle θ from μ has ω·n = c cos θ + √(1 − c²) sin θ cos φ: all its azimuths
// φ are on one side of the plane for θ < asin|c| (above if c > 0) and for θ > π − asin|c| (above
// if c < 0); in between, the fraction acos(−c cos θ / (√(1 − c²) sin θ)) / π is above. So C is the
// radial CDF mass of the first (or last) band plus the fraction integrated over the middle band
// in the CDF variable u, with u = u_lo + (u_hi − u_lo)(1 − cos πt)/2 (the fraction has √ ends)
// and the midpoint rule in t (`steps` nodes), normalised by the rule's own weights so that
// C(0) = 1/2 and C(−c) = 1 − C(c) hold to rounding; C(1) = F(1) = 1/(1 + e^{−κ}) exactly.
// The renderer reads it from a VmfHemisphereTable.
inline float vmfHemisphereCorrection(float cosMeanNormal, float kappa, int steps = 256) {
    const double c = cosMeanNormal, sinMeanNormal = std::sqrt(std::max(0.0, 1.0 - c * c));
    const double uLow = vmfRadialCdf(kappa, c * c / (1.0 + sinMeanNormal));  // d at θ = asin|c|
    const double uHigh = vmfRadialCdf(kappa, 1.0 + sinMeanNormal);           // d at θ = π − asin|c|
    double band = 0, weights = 0;  // Σ fraction · du/dt and Σ du/dt: the band's mean fraction
    for (int i = 0; i < steps; ++i) {
        const double t = (i + 0.5) / steps, weight = std::sin(M_PI * t);
        const double d = vmfOneMinusCosine(kappa, uLow + (uHigh - uLow) * 0.5 * (1.0 - std::cos(M_PI * t)));
        const double height = c * (1.0 - d), spread = sinMeanNormal * std::sqrt(d * (2.0 - d));
        const double fraction = spread > 0 ? std::acos(std::clamp(-height / spread, -1.0, 1.0)) / M_PI : 0.5;
        band += fraction * weight;
        weights += weight;
    }
    const double outside = c > 0 ? uLow : c < 0 ? 1.0 - uHigh : 0.0;
    return float(outside + (uHigh - uLow) * band / weights);
}

// C(c) tabulated once per κ (the paper precomputes it too) and read by linear interpolation on T,
// so that f / C(μ·n) (Eq. 35) is cheap and differentiable when μ moves with θ. The nodes are
// uniform over c ∈ [−w, w], w = min(1, 8/√κ): C varies over a band of a few kernel widths 1/√κ
// around grazing, and beyond 8 widths it is 0 or 1 to ~1e-15, so large κ keep their resolution.
class VmfHemisphereTable {
public:
    explicit VmfHemisphereTable(float kappa, int nodes = 1025) : halfWidth_(std::min(1.f, 8.f / std::sqrt(kappa))) {
        for (int i = 0; i < nodes; ++i)
            values_.push_back(vmfHemisphereCorrection(halfWidth_ * (2.f * float(i) / float(nodes - 1) - 1.f), kappa));
    }

    template <class T>
    T operator()(const T& cosMeanNormal) const {
        using namespace psdr::ad;
        using V = value_t<T>;
        const float last = float(values_.size() - 1);
        const T c = clamp(cosMeanNormal, T(-halfWidth_), T(halfWidth_));
        const T x = (c + halfWidth_) * (0.5f * last / halfWidth_);  // in node units
        const V cell = min(floor(value(x)), splat<V>(last - 1.f));
        index_t<T> i;
        if constexpr (Pack<V>) i = to_int(cell);
        else
            i = std::int32_t(cell);
        const T below = gather_param<T>(values_.data(), i, kNoParam);
        const T above = gather_param<T>(values_.data(), i + 1, kNoParam);
        return lerp(below, above, x - T(cell));
    }

private:
    float halfWidth_;
    std::vector<float> values_;
};

}  // namespace psdr
