// Reading parameters: param() makes an active leaf bound to a ParamIndex; gather_param() reads
// a parameter array generically (plain value for float T, leaf for taped T, per-lane for packets).
#pragma once

#include <psdr/ad/packet.h>
#include <psdr/ad/param.h>
#include <psdr/ad/traits.h>
#include <psdr/ad/var.h>
#include <psdr/ad/vector.h>

namespace psdr::ad {

PSDR_AD_INLINE Var<float> param(float value, ParamIndex i) {
    if (i == kNoParam) return Var<float>(value);
    return Var<float>(value, Tape<float>::local().leaf(std::int32_t(i)));
}

// Packet leaf: lane l belongs to parameter index[l] (kNoParam lanes are constants). Lanes that
// name the same parameter all scatter into it.
template <Pack V>
PSDR_AD_INLINE Var<V> param(V value, index_of<V> index) {
    if (all(index == -1)) return Var<V>(value);
    return Var<V>(value, Tape<V>::local().leaf(index));
}
template <Pack V>
PSDR_AD_INLINE Var<V> param(V value, ParamIndex i) {
    return param(value, index_of<V>{} + std::int32_t(i));
}

// One parameter read as any scalar type T (float: the plain value; packets: every lane).
template <class T>
PSDR_AD_INLINE T param(float value, ParamIndex i) {
    if constexpr (!is_taped<T>) return T(value);
    else if constexpr (lanes_of<T> == 1)
        return param(value, i);
    else
        return param(splat<value_t<T>>(value), i);
}

// Three consecutive parameters base, base + 1, base + 2 with the values v[0], v[1], v[2] (an RGB
// radiance, a translation) as one leaf record for all three; kNoParam gives constants.
template <class T>
PSDR_AD_INLINE Vec3<T> param_vec3(const float* v, ParamIndex base) {
    using V = value_t<T>;
    const Vec3<V> c(splat<V>(v[0]), splat<V>(v[1]), splat<V>(v[2]));
    if constexpr (!is_taped<T>) {
        return c;
    } else {
        if (base == kNoParam) return Vec3<T>(c);
        using Tp = Tape<V>;
        const std::uint32_t id = Tp::local().template leaves<3>(index_of<V>{} + std::int32_t(base));
        return {T(c.x, id), T(c.y, Tp::leaf_handle(id, 1)), T(c.z, Tp::leaf_handle(id, 2))};
    }
}

// values[offset] as T; with base != kNoParam it is the parameter base + offset. Lanes with
// active = false read nothing and yield a constant 0.
template <class T>
PSDR_AD_INLINE T gather_param(const float* values, index_t<T> offset, ParamIndex base,
                              mask_t<T> active = true_mask<mask_t<T>>()) {
    using V = value_t<T>;
    if constexpr (!Pack<V>) {
        const float v = active ? values[offset] : 0.f;
        if constexpr (is_taped<T>) {
            return param(v, active && base != kNoParam ? base + ParamIndex(offset) : kNoParam);
        } else {
            return v;
        }
    } else {
        const V v = gather<V>(values, offset, active);
        if constexpr (is_taped<T>) {
            if (base == kNoParam) return T(v);
            const index_of<V> idx = select(active, offset + std::int32_t(base), index_of<V>{} - 1);
            return param(v, idx);
        } else {
            return v;
        }
    }
}

// values[offset + 0, 1, 2] as a Vec3<T> (a vertex position, a texel's RGB): with base !=
// kNoParam the parameters base + offset + 0, 1, 2, recorded as three leaves with one tape check
// instead of three. Lanes with active = false read nothing and yield constant zeros.
template <class T>
PSDR_AD_INLINE Vec3<T> gather_param_vec3(const float* values, index_t<T> offset, ParamIndex base,
                                         mask_t<T> active = true_mask<mask_t<T>>()) {
    using V = value_t<T>;
    Vec3<V> v;
    index_t<T> idx;
    if constexpr (!Pack<V>) {
        if (active) v = {values[offset], values[offset + 1], values[offset + 2]};
        idx = active && base != kNoParam ? std::int32_t(base) + offset : -1;
    } else {
        V c[3];
        gather_n<3>(values, offset, active, c);
        v = {c[0], c[1], c[2]};
        idx = select(active, offset + std::int32_t(base), index_of<V>{} - 1);
    }
    if constexpr (!is_taped<T>) {
        return v;
    } else {
        if (base == kNoParam || all(idx == -1)) return Vec3<T>(v);
        const std::uint32_t id = Tape<V>::local().template leaves<3>(idx);
        return {T(v.x, id), T(v.y, Tape<V>::leaf_handle(id, 1)), T(v.z, Tape<V>::leaf_handle(id, 2))};
    }
}

}  // namespace psdr::ad
