// One-sided area emitters of the contract: radiance L·max(0, cos θ)^exponent towards the side of the
// geometric normal, nothing from the back. exponent 0 is Lambertian, larger values are spot-like.
// A smooth emitter (rectangles only, Loubet et al. 2019 §6) multiplies that by a falloff w(u, v) of
// the point's rectangle coordinates that goes to 0 at the border, so its outline is no
// discontinuity of the integrands.
#pragma once
#include <cmath>
#include <concepts>
#include <type_traits>
#include <psdr/ad/var.h>
#include <psdr/core/math.h>

namespace psdr {

// The float value of x: x itself, or an AD value's (whose value() ADL finds).
template <class T>
float scalarValue(const T& x) {
    if constexpr (std::is_same_v<T, float>) return x;
    else
        return value(x);
}

// 3t² − 2t³ of t clamped to [0, 1], on float or an AD type (whose value() ADL finds).
template <class T>
T smoothstep01(const T& t) {
    const float t0 = scalarValue(t);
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
    bool lambertian() const { return exponent == 0.0f; }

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
        if (lambertian()) return T(1.0f);
        if constexpr (std::is_same_v<T, float>) return std::pow(cosTheta, exponent);
        else
            return pow(cosTheta, T(exponent));
    }

    // L_e / L towards a direction making cos θ with the geometric normal: cos^exponent θ · w(u, v)
    // in front, 0 behind, at rectangle coordinates (u, v) (read only by smooth emitters). On float
    // or an AD type, for cos θ and for (u, v) alike.
    template <class T, class U>
    T eval(const T& cosTheta, const U& u, const U& v) const {
        if (!(scalarValue(cosTheta) > 0.0f)) return T(0.0f);
        return lobe(cosTheta) * falloff(u, v);
    }

    // L_e = L · eval for the radiance L as a Color or, on the tape, an ad::Vec3 (a parameter).
    template <class C, class T, class U>
    C emitted(const C& radiance, const T& cosTheta, const U& u, const U& v) const {
        return radiance * eval(cosTheta, u, v);
    }
    Color emitted(float cosTheta, Vec2 uv) const { return emitted(radiance, cosTheta, uv.x, uv.y); }

    // Power per unit area per unit radiance: ∫ cos^n θ · cos θ dω = 2π / (n + 2). For a smooth
    // emitter this is an upper bound (light selection stays valid, only less efficient).
    float powerFactor() const { return 2.0f * kPi / (exponent + 2.0f); }
};

// The emitter seam (docs/architecture.md, "Emitters and materials"): what the estimators read of
// an emitter type. eval is L_e / L on float and on the tape, so that the forward estimate and every
// taped contribution evaluate one formula; powerFactor weighs it for light selection. Points on
// an emitter are sampled by LightSampler (power-proportional triangle, uniform point), whose
// density is the sampling pdf of every emitter today.
template <class E>
concept Emitter = requires(const E& e, float c, Vec2 uv, ad::Real t) {
    { e.eval(c, uv.x, uv.y) } -> std::same_as<float>;
    { e.eval(t, uv.x, uv.y) } -> std::same_as<ad::Real>;
    { e.eval(t, t, t) } -> std::same_as<ad::Real>;
    { e.emitted(c, uv) } -> std::same_as<Color>;
    { e.powerFactor() } -> std::same_as<float>;
};
static_assert(Emitter<AreaEmitter>);

// (u, v) of x in the parallelogram o + u·a + v·b, by the dual basis (exact under affine transforms).
inline Vec2 parallelogramCoordinates(const Vec3& x, const Vec3& o, const Vec3& a, const Vec3& b) {
    const Vec3 d = x - o;
    const float aa = glm::dot(a, a), ab = glm::dot(a, b), bb = glm::dot(b, b);
    const float da = glm::dot(d, a), db = glm::dot(d, b), det = aa * bb - ab * ab;
    return Vec2((bb * da - ab * db) / det, (aa * db - ab * da) / det);
}

}  // namespace psdr
