// One-sided area emitters of the contract: radiance L·max(0, cos θ)^exponent towards the side of the
// geometric normal, nothing from the back. exponent 0 is Lambertian, larger values are spot-like.
// A smooth emitter (rectangles only, Loubet et al. 2019 §6) multiplies that by a falloff w(u, v) of
// the point's rectangle coordinates that goes to 0 at the border, so its outline is no
// discontinuity of the integrands.
#pragma once
#include <cmath>
#include <type_traits>
#include "core/math.h"

namespace psdr {

// 3t² − 2t³ of t clamped to [0, 1], on float or an AD type (whose value() ADL finds).
template <class T>
T smoothstep01(const T& t) {
    float t0 = 0.0f;
    if constexpr (std::is_same_v<T, float>) t0 = t;
    else t0 = value(t);
    if (!(t0 > 0.0f)) return T(0.0f);
    if (!(t0 < 1.0f)) return T(1.0f);
    return t * t * (T(3.0f) - t * 2.0f);
}

struct AreaEmitter {
    Color radiance{0.0f};
    float exponent = 0.0f;
    int mesh = -1;
    float smoothWidth = 0.0f;  // falloff width as a fraction of the side, in (0, 0.5]; 0 = sharp

    bool smooth() const { return smoothWidth > 0.0f; }

    // w(u, v) = s(u) s(1 − u) s(v) s(1 − v), s(t) = smoothstep(t / width): 1 inside, 0 on the
    // border with zero slope. Symmetric, so either corner can be the uv origin.
    template <class T>
    T falloff(const T& u, const T& v) const {
        if (!smooth()) return T(1.0f);
        const float k = 1.0f / smoothWidth;
        return smoothstep01(u * k) * smoothstep01((T(1.0f) - u) * k) * smoothstep01(v * k) *
               smoothstep01((T(1.0f) - v) * k);
    }

    // The lobe cos^exponent θ (1 for a Lambertian emitter) for cos θ > 0, on float or an AD type:
    // the forward estimate and every taped contribution share it.
    template <class T>
    T lobe(const T& cosTheta) const {
        if (exponent == 0.0f) return T(1.0f);
        if constexpr (std::is_same_v<T, float>) return std::pow(cosTheta, exponent);
        else return pow(cosTheta, T(exponent));
    }

    // Emitted radiance towards a direction making cos θ with the geometric normal, at rectangle
    // coordinates uv (read only by smooth emitters).
    Color emitted(float cosTheta, Vec2 uv) const {
        if (!(cosTheta > 0.0f)) return Color(0.0f);
        return radiance * lobe(cosTheta) * falloff(uv.x, uv.y);
    }
    // Power per unit area per unit radiance: ∫ cos^n θ · cos θ dω = 2π / (n + 2). For a smooth
    // emitter this is an upper bound (light selection stays valid, only less efficient).
    float powerFactor() const { return 2.0f * kPi / (exponent + 2.0f); }
};

// (u, v) of x in the parallelogram o + u·a + v·b, by the dual basis (exact under affine transforms).
inline Vec2 parallelogramCoordinates(const Vec3& x, const Vec3& o, const Vec3& a, const Vec3& b) {
    const Vec3 d = x - o;
    const float aa = glm::dot(a, a), ab = glm::dot(a, b), bb = glm::dot(b, b);
    const float da = glm::dot(d, a), db = glm::dot(d, b), det = aa * bb - ab * ab;
    return Vec2((bb * da - ab * db) / det, (aa * db - ab * da) / det);
}

}  // namespace psdr
