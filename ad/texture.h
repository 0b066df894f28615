// Bilinear lookup in an RGB float texture whose texels may be parameters: differentiable in the
// texels (the adjoint is scattered to the four texels) and in uv.
#pragma once

#include "ad/leaf.h"
#include "ad/packet.h"
#include "ad/param.h"
#include "ad/traits.h"
#include "ad/vector.h"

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
template <class V> PSDR_AD_INLINE index_of<V> wrap_index(V s0, int n) {
    using I = index_of<V>;
    const V q = floor(s0 * (1.f / float(n)));
    I i = to_int(s0 - q * float(n));
    i = select(i >= n, i - n, i);
    i = select(i < 0, i + n, i);
    return select(i < 0, I{}, select(i >= n, I{} + (n - 1), i));
}
}  // namespace detail

template <class T>
PSDR_AD_INLINE Vec3<T> bilinear(const TextureRef& tex, const Vec2<T>& uv,
                        mask_t<T> active = true_mask<mask_t<T>>()) {
    using V = value_t<T>;
    using I = index_t<T>;
    const T s = uv.x * float(tex.width) - 0.5f;
    const T t = uv.y * float(tex.height) - 0.5f;
    const V s0 = floor(value(s)), t0 = floor(value(t));
    const T fx = s - s0, fy = t - t0;

    const I x0 = detail::wrap_index(s0, tex.width), y0 = detail::wrap_index(t0, tex.height);
    const I x1 = select(x0 + 1 == tex.width, I{}, x0 + 1);
    const I y1 = select(y0 + 1 == tex.height, I{}, y0 + 1);
    const I k00 = 3 * (y0 * tex.width + x0), k10 = 3 * (y0 * tex.width + x1);
    const I k01 = 3 * (y1 * tex.width + x0), k11 = 3 * (y1 * tex.width + x1);

    const T gx = 1.f - fx, gy = 1.f - fy;
    const T w00 = gx * gy, w10 = fx * gy, w01 = gx * fy, w11 = fx * fy;
    Vec3<T> r;
    for (int c = 0; c < 3; ++c) {
        const T t00 = gather_param<T>(tex.texels, k00 + c, tex.base, active);
        const T t10 = gather_param<T>(tex.texels, k10 + c, tex.base, active);
        const T t01 = gather_param<T>(tex.texels, k01 + c, tex.base, active);
        const T t11 = gather_param<T>(tex.texels, k11 + c, tex.base, active);
        r[c] = fma(t11, w11, fma(t01, w01, fma(t10, w10, t00 * w00)));
    }
    return r;
}

}  // namespace psdr::ad
