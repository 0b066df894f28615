// Bilinear lookup in an RGB float texture whose texels may be parameters: differentiable in the
// texels (the adjoint is scattered to the four texels) and in uv.
#pragma once

#include <psdr/ad/leaf.h>
#include <psdr/ad/packet.h>
#include <psdr/ad/param.h>
#include <psdr/ad/traits.h>
#include <psdr/ad/vector.h>

namespace psdr::ad {

// Row-major width x height RGB texels; uv (0,0) is the top-left corner, texel (i, j) has its
// centre at ((i+0.5)/width, (j+0.5)/height) and wraps around (repeat). With base != kNoParam,
// texel (x, y) channel c is the parameter base + 3*(y*width + x) + c.
struct TextureRef {
    const float* texels = nullptr;
    int width = 0, height = 0;
    ParamIndex base = kNoParam;
};

namespace detail {
// floor(s) as a texel index wrapped into [0, n); NaN and huge inputs end up clamped in range.
template <class V>
PSDR_AD_INLINE index_of<V> wrap_index(V s0, int n) {
    using I = index_of<V>;
    const V q = floor(s0 * (1.f / float(n)));
    I i = to_int(s0 - q * float(n));
    // Compares, not i ± n: NaN and huge inputs convert to INT_MIN, where i − n would overflow.
    i = select(i == n, I{}, i);             // s0 − q·n rounded up to n
    i = select(i == -1, I{} + (n - 1), i);  // or down to −1
    return select(i < 0, I{}, select(i >= n, I{} + (n - 1), i));
}
}  // namespace detail

// The four texels a bilinear lookup at uv reads (offsets of their red channel) and their
// weights: the lookup is w00·t00 + w10·t10 + w01·t01 + w11·t11, with the cell fractions fx, fy.
template <class V>
struct BilinearFootprint {
    index_of<V> k00, k10, k01, k11;
    V fx, fy, w00, w10, w01, w11;
};
template <class V>
PSDR_AD_INLINE BilinearFootprint<V> bilinear_footprint(const TextureRef& tex, V u, V v) {
    using I = index_of<V>;
    const V s = u * float(tex.width) - 0.5f;
    const V t = v * float(tex.height) - 0.5f;
    const V s0 = floor(s), t0 = floor(t);
    BilinearFootprint<V> f;
    f.fx = s - s0;
    f.fy = t - t0;
    const I x0 = detail::wrap_index(s0, tex.width), y0 = detail::wrap_index(t0, tex.height);
    const I x1 = select(x0 + 1 == tex.width, I{}, x0 + 1);
    const I y1 = select(y0 + 1 == tex.height, I{}, y0 + 1);
    f.k00 = 3 * (y0 * tex.width + x0), f.k10 = 3 * (y0 * tex.width + x1);
    f.k01 = 3 * (y1 * tex.width + x0), f.k11 = 3 * (y1 * tex.width + x1);
    const V gx = 1.f - f.fx, gy = 1.f - f.fy;
    f.w00 = gx * gy, f.w10 = f.fx * gy, f.w01 = gx * f.fy, f.w11 = f.fx * f.fy;
    return f;
}

// Taped: at fixed uv one weighted record of the four texels (partials = the bilinear weights,
// shared by the channels; material-form estimators look textures up at fixed uv); with uv active
// one node per channel with edges to its four texels and to uv (partials = the finite-difference
// slopes of the cell).
template <class T>
PSDR_AD_INLINE Vec3<T> bilinear(const TextureRef& tex, const Vec2<T>& uv, mask_t<T> active = true_mask<mask_t<T>>()) {
    using V = value_t<T>;
    const BilinearFootprint<V> f = bilinear_footprint(tex, value(uv.x), value(uv.y));
    const V &fx = f.fx, &fy = f.fy, &w00 = f.w00, &w10 = f.w10, &w01 = f.w01, &w11 = f.w11;
    const V gx = 1.f - fx, gy = 1.f - fy;
    // Each texel's RGB as one record of three leaves (packets: one transposing load).
    const Vec3<T> c00 = gather_param_vec3<T>(tex.texels, f.k00, tex.base, active);
    const Vec3<T> c10 = gather_param_vec3<T>(tex.texels, f.k10, tex.base, active);
    const Vec3<T> c01 = gather_param_vec3<T>(tex.texels, f.k01, tex.base, active);
    const Vec3<T> c11 = gather_param_vec3<T>(tex.texels, f.k11, tex.base, active);
    const Vec3<V> v00 = value(c00), v10 = value(c10), v01 = value(c01), v11 = value(c11);
    Vec3<V> r;
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) r[c] = fma(v11[c], w11, fma(v01[c], w01, fma(v10[c], w10, v00[c] * w00)));
    if constexpr (!is_taped<T>) {
        return r;
    } else {
        if (!(uv.x.node | uv.y.node)) {
            if (!(detail::ids(c00) | detail::ids(c10) | detail::ids(c01) | detail::ids(c11))) return Vec3<T>(r);
            auto rec = Tape<V>::local().template record<Tape<V>::kWeighted4>();
            rec.p[0] = w00, rec.p[1] = w10, rec.p[2] = w01, rec.p[3] = w11;
            detail::put_links(rec.l, c00), detail::put_links(rec.l + 3, c10), detail::put_links(rec.l + 6, c01),
                detail::put_links(rec.l + 9, c11);
            return detail::record_outputs<T>(r, rec.commit());
        }
        Vec3<T> t;
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c) {
            // d r / d fx and d fx / d u = width (the floor is piecewise constant).
            const V du = (gy * (v10[c] - v00[c]) + fy * (v11[c] - v01[c])) * float(tex.width);
            const V dv = (gx * (v01[c] - v00[c]) + fx * (v11[c] - v10[c])) * float(tex.height);
            t[c] = T::record_n(r[c], c00[c].edge(w00), c10[c].edge(w10), c01[c].edge(w01), c11[c].edge(w11),
                               uv.x.edge(du), uv.y.edge(dv));
        }
        return t;
    }
}

}  // namespace psdr::ad
