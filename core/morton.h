// Morton (Z-order) codes: the bits of a point's grid coordinates interleaved, so that points near
// each other mostly get codes near each other. Sorting work by them makes the lookups and rays of
// successive samples coherent.
#pragma once
#include <cstdint>
#include <psdr/core/math.h>

namespace psdr {

// x's bits moved apart in steps: step i shifts a copy by shifts[i] and keeps masks[i].
inline uint32_t spreadBits(uint32_t x, const uint32_t (&masks)[4], const int (&shifts)[4]) {
    for (int i = 0; i < 4; ++i) x = (x | (x << shifts[i])) & masks[i];
    return x;
}

// The low 10 bits of x moved to every third bit.
inline uint32_t spreadBits3(uint32_t x) {
    return spreadBits(x & 0x3ffu, {0x030000ffu, 0x0300f00fu, 0x030c30c3u, 0x09249249u}, {16, 8, 4, 2});
}

// The low 16 bits of x moved to every second bit.
inline uint32_t spreadBits2(uint32_t x) {
    return spreadBits(x & 0xffffu, {0x00ff00ffu, 0x0f0f0f0fu, 0x33333333u, 0x55555555u}, {8, 4, 2, 1});
}

// t in [0, 1] on a grid of `cells` (outside and NaN clamp to the ends).
inline uint32_t gridCell(float t, uint32_t cells) {
    if (!(t > 0.0f)) return 0;
    return t >= 1.0f ? cells - 1 : uint32_t(t * float(cells));
}

// Code of p on a 1024³ grid over the box [lower, upper].
inline uint32_t mortonCode(const Vec3& p, const Vec3& lower, const Vec3& upper) {
    const Vec3 t = (p - lower) / glm::max(upper - lower, Vec3(1e-30f));
    return spreadBits3(gridCell(t.x, 1024)) | spreadBits3(gridCell(t.y, 1024)) << 1 |
           spreadBits3(gridCell(t.z, 1024)) << 2;
}

// Code of a film point by its pixel (coordinates up to 65535).
inline uint32_t mortonCode(Vec2 film) {
    return spreadBits2(gridCell(film.x / 65536.0f, 65536)) | spreadBits2(gridCell(film.y / 65536.0f, 65536)) << 1;
}

}  // namespace psdr
