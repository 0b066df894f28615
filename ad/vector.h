// Vec2<T>, Vec3<T>: small vectors over any scalar type (float, packet, Var), with the geometric
// vocabulary estimators need. glm vectors convert in as detached constants.
#pragma once

#include <cfloat>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <psdr/ad/float_math.h>
#include <psdr/ad/packet.h>
#include <psdr/ad/traits.h>
#include <psdr/ad/var.h>

namespace psdr::ad {

template <class T>
struct Vec2 {
    T x{}, y{};

    Vec2() = default;
    Vec2(T x_, T y_) : x(x_), y(y_) {}
    Vec2(const glm::vec2& v) : x(v.x), y(v.y) {}
    template <class U>
    requires(!std::is_same_v<T, U> && std::is_convertible_v<U, T>) Vec2(const Vec2<U>& v) : x(v.x), y(v.y) {}

    PSDR_AD_INLINE friend Vec2 operator+(const Vec2& a, const Vec2& b) { return {a.x + b.x, a.y + b.y}; }
    PSDR_AD_INLINE friend Vec2 operator-(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.y - b.y}; }
    PSDR_AD_INLINE friend Vec2 operator*(const Vec2& a, const T& s) { return {a.x * s, a.y * s}; }
    PSDR_AD_INLINE friend Vec2 operator*(const T& s, const Vec2& a) { return {s * a.x, s * a.y}; }
};

template <class T>
struct Vec3 {
    T x{}, y{}, z{};

    Vec3() = default;
    Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
    Vec3(const glm::vec3& v) : x(v.x), y(v.y), z(v.z) {}
    template <class U>
    requires(!std::is_same_v<T, U> && std::is_convertible_v<U, T>) Vec3(const Vec3<U>& v) : x(v.x), y(v.y), z(v.z) {}

    T& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
    const T& operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }

    PSDR_AD_INLINE friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    PSDR_AD_INLINE friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    PSDR_AD_INLINE friend Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
    // Component-wise product (colours).
    PSDR_AD_INLINE friend Vec3 operator*(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
    PSDR_AD_INLINE friend Vec3 operator*(const Vec3& a, const T& s) { return {a.x * s, a.y * s, a.z * s}; }
    PSDR_AD_INLINE friend Vec3 operator*(const T& s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
    PSDR_AD_INLINE friend Vec3 operator/(const Vec3& a, const T& s) {
        const T inv = T(1.f) / s;
        return a * inv;
    }
    Vec3& operator+=(const Vec3& b) { return *this = *this + b; }
    Vec3& operator-=(const Vec3& b) { return *this = *this - b; }
    Vec3& operator*=(const T& s) { return *this = *this * s; }
};

namespace detail {
// The three output slots of a vector record as a Vec3.
template <class T>
PSDR_AD_INLINE Vec3<T> record_outputs(const Vec3<value_t<T>>& r, std::uint32_t first) {
    constexpr std::uint32_t step = Tape<value_t<T>>::kIdStep;
    return {T(r.x, first), T(r.y, first + step), T(r.z, first + 2 * step)};
}
// The links of a vector parent: one per component (0, the sink, for constant ones).
template <class T>
PSDR_AD_INLINE void put_links(std::int32_t* l, const Vec3<T>& v) {
    l[0] = std::int32_t(v.x.node), l[1] = std::int32_t(v.y.node), l[2] = std::int32_t(v.z.node);
}
template <class T>
PSDR_AD_INLINE std::uint32_t ids(const Vec3<T>& v) {
    return v.x.node | v.y.node | v.z.node;
}
}  // namespace detail

// a * s + b, component-wise.
template <class T>
PSDR_AD_INLINE Vec3<T> fma(const Vec3<T>& a, const T& s, const Vec3<T>& b) {
    return {fma(a.x, s, b.x), fma(a.y, s, b.y), fma(a.z, s, b.z)};
}
// dot and length are fused on taped types: one node whose edges carry the exact local partials
// (dot: one node with up to 6 edges instead of 5 nodes); cross and normalize are vector records
// (ad/tape.h), whose three results share their partials.
// The primal values are computed with the same float operations as the untaped code, so float,
// Real and RealP agree bit for bit.
template <class T>
PSDR_AD_INLINE T dot(const Vec3<T>& a, const Vec3<T>& b) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const V r = fma(a.x.val, b.x.val, fma(a.y.val, b.y.val, a.z.val * b.z.val));
        // A constant side (channel weights, a fixed direction) gets no edges.
        if (!(b.x.node | b.y.node | b.z.node))
            return T::record_n(r, a.x.edge(b.x.val), a.y.edge(b.y.val), a.z.edge(b.z.val));
        if (!(a.x.node | a.y.node | a.z.node))
            return T::record_n(r, b.x.edge(a.x.val), b.y.edge(a.y.val), b.z.edge(a.z.val));
        return T::record_n(r, a.x.edge(b.x.val), a.y.edge(b.y.val), a.z.edge(b.z.val), b.x.edge(a.x.val),
                           b.y.edge(a.y.val), b.z.edge(a.z.val));
    } else {
        return fma(a.x, b.x, fma(a.y, b.y, a.z * b.z));
    }
}
template <class T>
PSDR_AD_INLINE Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const Vec3<V> va = value(a), vb = value(b);
        const Vec3<V> r = cross(va, vb);
        if (!(detail::ids(a) | detail::ids(b))) return Vec3<T>(r);
        auto rec = Tape<V>::local().template record<Tape<V>::kCross>();
        rec.p[0] = va.x, rec.p[1] = va.y, rec.p[2] = va.z, rec.p[3] = vb.x, rec.p[4] = vb.y, rec.p[5] = vb.z;
        detail::put_links(rec.l, a), detail::put_links(rec.l + 3, b);
        return detail::record_outputs<T>(r, rec.commit());
    } else {
        return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    }
}
template <class T>
PSDR_AD_INLINE T squared_length(const Vec3<T>& v) {
    return dot(v, v);
}
// Subgradient at the zero vector: 0 (sqrt's convention). Taped: one node, partials v / |v|.
template <class T>
PSDR_AD_INLINE T length(const Vec3<T>& v) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const V x = v.x.val, y = v.y.val, z = v.z.val;
        const V r = sqrt(fma(x, x, fma(y, y, z * z)));
        if (!(v.x.node | v.y.node | v.z.node)) return T(r, 0);
        const auto ok = r > 0.f;
        const V inv = select(ok, 1.f / r, V{});
        return T::record_n(r, v.x.edge(x * inv), v.y.edge(y * inv), v.z.edge(z * inv));
    } else {
        return sqrt(dot(v, v));
    }
}

// Vectors with |v|^2 below FLT_MIN (|v| < ~1.1e-19) normalise to the zero vector with zero
// derivative instead of inf/NaN. 1/sqrt rather than rsqrt: the rsqrt partial -|v|^-3/2 would
// overflow float for |v| < ~1e-13, while the exact Jacobian (I - n n^T)/|v| is at most |v|^-1.
// Taped: one normalize record (partials n̂ and 1/|v|, from which the sweep applies that Jacobian).
template <class T>
PSDR_AD_INLINE Vec3<T> normalize(const Vec3<T>& v) {
    if constexpr (is_taped<T>) {
        using V = value_t<T>;
        const V x = v.x.val, y = v.y.val, z = v.z.val;
        const V l2 = fma(x, x, fma(y, y, z * z));
        const auto ok = l2 > FLT_MIN;
        const V inv = select(ok, 1.f / sqrt(l2), V{});
        const V nx = x * inv, ny = y * inv, nz = z * inv;
        if (!(v.x.node | v.y.node | v.z.node)) return {T(nx, 0), T(ny, 0), T(nz, 0)};
        auto rec = Tape<V>::local().template record<Tape<V>::kNormalize>();
        rec.p[0] = nx, rec.p[1] = ny, rec.p[2] = nz, rec.p[3] = inv;
        detail::put_links(rec.l, v), rec.l[3] = 0;
        return detail::record_outputs<T>(Vec3<V>(nx, ny, nz), rec.commit());
    } else {
        const T l2 = dot(v, v);
        const T inv = select(l2 > T(FLT_MIN), T(1.f) / sqrt(l2), T(0.f));
        return v * inv;
    }
}
template <class T>
PSDR_AD_INLINE Vec3<T> lerp(const Vec3<T>& a, const Vec3<T>& b, const T& t) {
    return a + (b - a) * t;
}
template <class T>
PSDR_AD_INLINE T lerp(const T& a, const T& b, const T& t) {
    return fma(t, b - a, a);
}

template <class T>
PSDR_AD_INLINE Vec3<value_t<T>> value(const Vec3<T>& v) {
    return {value(v.x), value(v.y), value(v.z)};
}
template <class T>
PSDR_AD_INLINE Vec2<value_t<T>> value(const Vec2<T>& v) {
    return {value(v.x), value(v.y)};
}
template <class T>
PSDR_AD_INLINE Vec3<T> detach(const Vec3<T>& v) {
    return {detach(v.x), detach(v.y), detach(v.z)};
}
template <class T>
PSDR_AD_INLINE Vec2<T> detach(const Vec2<T>& v) {
    return {detach(v.x), detach(v.y)};
}

template <class T>
PSDR_AD_INLINE Vec3<T> select(const mask_t<T>& m, const Vec3<T>& a, const Vec3<T>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace psdr::ad
