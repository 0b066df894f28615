// W-lane float/int packets on GCC vector extensions, plus the lane-wise math the taped types and
// the generic estimator code need. Lane l of every operation equals the float operation on lane l.
#pragma once

#include <immintrin.h>

#include <cmath>
#include <cstdint>
#include <type_traits>

#ifndef PSDR_SIMD_WIDTH
#define PSDR_SIMD_WIDTH 8
#endif

// Hot-path functions are forced inline: a recorded operation must compile to a few stores, and
// GCC's size heuristics otherwise outline the taped operators.
#define PSDR_AD_INLINE [[gnu::always_inline]] inline

namespace psdr::ad {

// vector_size cannot depend on a template argument through an alias, so widths are spelled out.
template <int W>
struct PackOf;
template <>
struct PackOf<4> {
    typedef float F __attribute__((vector_size(16)));
    typedef std::int32_t I __attribute__((vector_size(16)));
};
template <>
struct PackOf<8> {
    typedef float F __attribute__((vector_size(32)));
    typedef std::int32_t I __attribute__((vector_size(32)));
};
template <>
struct PackOf<16> {
    typedef float F __attribute__((vector_size(64)));
    typedef std::int32_t I __attribute__((vector_size(64)));
};

template <int W>
using PackF = typename PackOf<W>::F;
template <int W>
using PackI = typename PackOf<W>::I;

inline constexpr int kWidth = PSDR_SIMD_WIDTH;
using FloatP = PackF<kWidth>;
using IntP = PackI<kWidth>;
using MaskP = IntP;  // lanes are all ones (true) or zero (false), as vector comparisons produce

template <class V>
constexpr bool detect_pack() {
    if constexpr (sizeof(V) == 16) return std::is_same_v<V, PackF<4>>;
    else if constexpr (sizeof(V) == 32)
        return std::is_same_v<V, PackF<8>>;
    else if constexpr (sizeof(V) == 64)
        return std::is_same_v<V, PackF<16>>;
    else
        return false;
}
template <class V>
concept Pack = detect_pack<V>();

// Number of lanes of a primal value type (1 for float).
template <class V>
inline constexpr int lanes_v = 1;
template <Pack V>
inline constexpr int lanes_v<V> = int(sizeof(V) / sizeof(float));

// Matching mask / index types: bool and int32 for float, int vectors for packs.
template <class V>
struct LaneTypes {
    using Mask = bool;
    using Index = std::int32_t;
};
template <Pack V>
struct LaneTypes<V> {
    using Mask = PackI<lanes_v<V>>;
    using Index = PackI<lanes_v<V>>;
};
template <class V>
using mask_of = typename LaneTypes<V>::Mask;
template <class V>
using index_of = typename LaneTypes<V>::Index;

// A mask with every lane on (true for bool).
template <class M>
PSDR_AD_INLINE M true_mask() {
    if constexpr (std::is_same_v<M, bool>) return true;
    else
        return M{} == M{};
}

template <class V>
PSDR_AD_INLINE V splat(float x) {
    if constexpr (Pack<V>) return V{} + x;
    else
        return x;
}

template <Pack V>
PSDR_AD_INLINE V select(mask_of<V> m, V a, V b) {
    return m ? a : b;
}
PSDR_AD_INLINE PackI<4> select(PackI<4> m, PackI<4> a, PackI<4> b) { return m ? a : b; }
PSDR_AD_INLINE PackI<8> select(PackI<8> m, PackI<8> a, PackI<8> b) { return m ? a : b; }
#if defined(__AVX512F__)
PSDR_AD_INLINE PackI<16> select(PackI<16> m, PackI<16> a, PackI<16> b) { return m ? a : b; }
#endif

// Lane tests via movemask: the sweep asks "any lane live?" once per node.
PSDR_AD_INLINE bool any(PackI<4> m) { return _mm_movemask_ps(__m128(m)) != 0; }
PSDR_AD_INLINE bool all(PackI<4> m) { return _mm_movemask_ps(__m128(m)) == 0xf; }
#if defined(__AVX__)
PSDR_AD_INLINE bool any(PackI<8> m) { return _mm256_movemask_ps(__m256(m)) != 0; }
PSDR_AD_INLINE bool all(PackI<8> m) { return _mm256_movemask_ps(__m256(m)) == 0xff; }
#endif
#if defined(__AVX512F__)
PSDR_AD_INLINE bool any(PackI<16> m) { return _mm512_test_epi32_mask(__m512i(m), __m512i(m)) != 0; }
PSDR_AD_INLINE bool all(PackI<16> m) { return _mm512_test_epi32_mask(__m512i(m), __m512i(m)) == 0xffff; }
#endif
template <class M>
PSDR_AD_INLINE bool none(M m) {
    return !any(m);
}

// Bit l set for each true lane l.
template <int W>
PSDR_AD_INLINE unsigned lane_bits(PackI<W> m) {
#if defined(__AVX512F__)
    if constexpr (W == 16) return _mm512_test_epi32_mask(__m512i(m), __m512i(m));
#endif
#if defined(__AVX__)
    if constexpr (W == 8) return unsigned(_mm256_movemask_ps(__m256(m)));
#endif
    if constexpr (W == 4) return unsigned(_mm_movemask_ps(__m128(m)));
    unsigned bits = 0;
    for (int l = 0; l < W; ++l) bits |= unsigned(m[l] != 0) << l;
    return bits;
}

// The sum of the lanes in double precision: each lane converted exactly, then added (pairwise for
// W = 8 with AVX, in lane order otherwise).
template <Pack V>
PSDR_AD_INLINE double sum_lanes(V a) {
#if defined(__AVX__)
    if constexpr (lanes_v<V> == 8) {
        const __m256 v = __m256(a);
        const __m256d s =
            _mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(v)), _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
        const __m128d t = _mm_add_pd(_mm256_castpd256_pd128(s), _mm256_extractf128_pd(s, 1));
        return _mm_cvtsd_f64(_mm_add_sd(t, _mm_unpackhi_pd(t, t)));
    }
#endif
    double s = 0;
    for (int l = 0; l < lanes_v<V>; ++l) s += double(a[l]);
    return s;
}

// sum[index[l]] += a[l] for every lane (in lane order, so lanes may name the same entry), in
// double precision; every index must be valid.
template <Pack V>
PSDR_AD_INLINE void add_lanes(double* sum, index_of<V> index, V a) {
    for (int l = 0; l < lanes_v<V>; ++l) sum[index[l]] += double(a[l]);
}

// sum[index[l] + c] += a_c[l] for c < 3 and every lane (three consecutive entries per lane: a
// vertex, an RGB texel), in lane order, in double precision; every index must be valid. The
// indices are read from memory, lane by lane (one load each, not an extract and a sign extension).
template <Pack V>
PSDR_AD_INLINE void add_lanes3(double* sum, const index_of<V>& indices, V a0, V a1, V a2) {
    const std::int32_t* const index = reinterpret_cast<const std::int32_t*>(&indices);
#if defined(__AVX__)
    if constexpr (lanes_v<V> == 8) {
        // Transposed to one (a0, a1, a2, 0) quad per lane: lane l in half l / 4 of q[l % 4].
        const __m256 x = __m256(a0), y = __m256(a1), z = __m256(a2), zero = _mm256_setzero_ps();
        const __m256 xy_lo = _mm256_unpacklo_ps(x, y), xy_hi = _mm256_unpackhi_ps(x, y);
        const __m256 z0_lo = _mm256_unpacklo_ps(z, zero), z0_hi = _mm256_unpackhi_ps(z, zero);
        const __m256 q[4] = {_mm256_shuffle_ps(xy_lo, z0_lo, 0x44), _mm256_shuffle_ps(xy_lo, z0_lo, 0xee),
                             _mm256_shuffle_ps(xy_hi, z0_hi, 0x44), _mm256_shuffle_ps(xy_hi, z0_hi, 0xee)};
        for (int l = 0; l < 8; ++l) {
            const __m256d d =
                _mm256_cvtps_pd(l < 4 ? _mm256_castps256_ps128(q[l]) : _mm256_extractf128_ps(q[l - 4], 1));
            double* const s = sum + index[l];
            _mm_storeu_pd(s, _mm_add_pd(_mm256_castpd256_pd128(d), _mm_loadu_pd(s)));
            s[2] += _mm_cvtsd_f64(_mm256_extractf128_pd(d, 1));
        }
        return;
    }
#endif
    for (int l = 0; l < lanes_v<V>; ++l) {
        double* const s = sum + index[l];
        s[0] += double(a0[l]);
        s[1] += double(a1[l]);
        s[2] += double(a2[l]);
    }
}

// values[offset[l]] in the active lanes, 0 elsewhere (inactive offsets are not read): one
// hardware gather where the ISA has it.
template <Pack V>
PSDR_AD_INLINE V gather(const float* values, index_of<V> offset, mask_of<V> active) {
#if defined(__AVX512F__)
    if constexpr (lanes_v<V> == 16)
        return V(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), __mmask16(lane_bits<16>(active)), __m512i(offset),
                                          values, 4));
#endif
#if defined(__AVX2__)
    if constexpr (lanes_v<V> == 8)
        return V(_mm256_mask_i32gather_ps(_mm256_setzero_ps(), values, __m256i(offset), __m256(active), 4));
    if constexpr (lanes_v<V> == 4)
        return V(_mm_mask_i32gather_ps(_mm_setzero_ps(), values, __m128i(offset), __m128(active), 4));
#endif
    V v;
    for (int l = 0; l < lanes_v<V>; ++l) v[l] = active[l] ? values[offset[l]] : 0.f;
    return v;
}

// values[offset[l] + c] for c < N of each active lane as N packets (N = 2: a uv pair, N = 3: a
// vertex position, an RGB texel), 0 in inactive lanes, which read nothing. Eight lanes, all active
// (the common case), load N floats per lane and transpose: cheaper than N hardware gathers.
template <int N, Pack V>
PSDR_AD_INLINE void gather_n(const float* values, index_of<V> offset, mask_of<V> active, V (&out)[N]) {
    static_assert(N == 2 || N == 3, "psdr::ad::gather_n: pairs and triples");
#if defined(__AVX2__)
    if constexpr (lanes_v<V> == 8) {
        if (lane_bits<8>(active) == 0xff) {
            // One lane's N floats, zero above (a masked load never reads lane 3 of a triple).
            const auto load = [values](std::int32_t o) {
                if constexpr (N == 2) return _mm_castsi128_ps(_mm_loadu_si64(values + o));
                else
                    return _mm_maskload_ps(values + o, _mm_setr_epi32(-1, -1, -1, 0));
            };
            __m256 t[4];  // lane l in the low half, lane l + 4 in the high half
            for (int l = 0; l < 4; ++l)
                t[l] = _mm256_insertf128_ps(_mm256_castps128_ps256(load(offset[l])), load(offset[l + 4]), 1);
            const __m256 lo01 = _mm256_unpacklo_ps(t[0], t[1]), lo23 = _mm256_unpacklo_ps(t[2], t[3]);
            out[0] = V(_mm256_shuffle_ps(lo01, lo23, 0x44));
            out[1] = V(_mm256_shuffle_ps(lo01, lo23, 0xee));
            if constexpr (N == 3)
                out[2] = V(_mm256_shuffle_ps(_mm256_unpackhi_ps(t[0], t[1]), _mm256_unpackhi_ps(t[2], t[3]), 0x44));
            return;
        }
    }
#endif
    for (int c = 0; c < N; ++c) out[c] = gather<V>(values, offset + c, active);
}

// Lane-wise application of a float function. Used for transcendentals so that every lane is
// bit-identical to the float code path (the vector loops of libm would differ by an ulp or two).
template <Pack V, class F>
PSDR_AD_INLINE V map(V x, F f) {
    V r;
    for (int l = 0; l < lanes_v<V>; ++l) r[l] = f(x[l]);
    return r;
}
template <Pack V, class F>
PSDR_AD_INLINE V map(V x, V y, F f) {
    V r;
    for (int l = 0; l < lanes_v<V>; ++l) r[l] = f(x[l], y[l]);
    return r;
}

// Correctly rounded operations map to vector instructions (same result as float per lane).
template <Pack V>
PSDR_AD_INLINE V sqrt(V x) {
    if constexpr (lanes_v<V> == 4) return _mm_sqrt_ps(x);
#if defined(__AVX__)
    else if constexpr (lanes_v<V> == 8)
        return _mm256_sqrt_ps(x);
#endif
#if defined(__AVX512F__)
    else if constexpr (lanes_v<V> == 16)
        return _mm512_sqrt_ps(x);
#endif
    else
        return map(x, [](float a) { return std::sqrt(a); });
}
template <Pack V>
PSDR_AD_INLINE V rsqrt(V x) {
    return 1.f / sqrt(x);
}
template <Pack V>
PSDR_AD_INLINE V abs(V x) {
    using I = PackI<lanes_v<V>>;
    return (V)((I)x & 0x7fffffff);
}
template <Pack V>
PSDR_AD_INLINE V floor(V x) {
#if defined(__SSE4_1__)
    if constexpr (lanes_v<V> == 4) return _mm_floor_ps(x);
#endif
#if defined(__AVX__)
    if constexpr (lanes_v<V> == 8) return _mm256_floor_ps(x);
#endif
#if defined(__AVX512F__)
    if constexpr (lanes_v<V> == 16) return _mm512_roundscale_ps(x, _MM_FROUND_TO_NEG_INF);
#endif
    return map(x, [](float a) { return std::floor(a); });
}
// Ties and NaNs resolve like the float versions in float_math.h (first operand wins ties).
template <Pack V>
PSDR_AD_INLINE V min(V a, V b) {
    return b < a ? b : a;
}
template <Pack V>
PSDR_AD_INLINE V max(V a, V b) {
    return a < b ? b : a;
}
template <Pack V>
PSDR_AD_INLINE V clamp(V x, V lo, V hi) {
    return min(max(x, lo), hi);
}
template <Pack V>
PSDR_AD_INLINE V fma(V a, V b, V c) {
#if defined(__FMA__)
    if constexpr (lanes_v<V> == 4) return _mm_fmadd_ps(a, b, c);
    if constexpr (lanes_v<V> == 8) return _mm256_fmadd_ps(a, b, c);
#endif
#if defined(__AVX512F__)
    if constexpr (lanes_v<V> == 16) return _mm512_fmadd_ps(a, b, c);
#endif
    V r;
    for (int l = 0; l < lanes_v<V>; ++l) r[l] = std::fma(a[l], b[l], c[l]);
    return r;
}
template <Pack V>
PSDR_AD_INLINE V exp(V x) {
    return map(x, [](float a) { return std::exp(a); });
}
template <Pack V>
PSDR_AD_INLINE V log(V x) {
    return map(x, [](float a) { return std::log(a); });
}
template <Pack V>
PSDR_AD_INLINE V sin(V x) {
    return map(x, [](float a) { return std::sin(a); });
}
template <Pack V>
PSDR_AD_INLINE V cos(V x) {
    return map(x, [](float a) { return std::cos(a); });
}
template <Pack V>
PSDR_AD_INLINE V acos(V x) {
    return map(x, [](float a) { return std::acos(std::fmin(std::fmax(a, -1.f), 1.f)); });
}
template <Pack V>
PSDR_AD_INLINE V atan2(V y, V x) {
    return map(y, x, [](float a, float b) { return std::atan2(a, b); });
}
template <Pack V>
PSDR_AD_INLINE V pow(V x, V y) {
    return map(x, y, [](float a, float b) { return std::pow(a, b); });
}

template <Pack V>
PSDR_AD_INLINE V value(V x) {
    return x;
}
template <Pack V>
PSDR_AD_INLINE V detach(V x) {
    return x;
}

template <Pack V>
PSDR_AD_INLINE index_of<V> to_int(V x) {
    return __builtin_convertvector(x, PackI<lanes_v<V>>);
}

}  // namespace psdr::ad
