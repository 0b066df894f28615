// Counter-based random numbers: (seed, stream key, dimension) -> uniform float, so a pixel's
// samples do not depend on which thread renders it or in what order.
#pragma once
#include <cstdint>

namespace psdr {

// SplitMix64 finaliser: a bijective 64-bit mixer with good avalanche.
inline constexpr uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// A stream of uniforms for one (seed, purpose, frame, pixel, sample) tuple. Each call to next()
// advances a dimension counter; the value is a hash of the key and the counter.
class Rng {
public:
    Rng(uint64_t seed, uint64_t purpose, uint64_t frame, uint64_t pixel, uint64_t sample)
        : key_(mix64(mix64(mix64(mix64(mix64(seed) ^ purpose) ^ frame) ^ pixel) ^ sample)) {}

    // Uniform in [0, 1): the top 24 bits, so every value is exactly representable as a float.
    float next() { return float(mix64(key_ ^ (dimension_++ * 0xd1b54a32d192ed03ull)) >> 40) * 0x1p-24f; }
    uint64_t dimension() const { return dimension_; }
    void skipTo(uint64_t dimension) { dimension_ = dimension; }

private:
    uint64_t key_;
    uint64_t dimension_ = 0;
};

// The pixel field of a key: the camera index above bit 40, so the views of a multi-view pass draw
// independent streams; below it the pixel index y·W + x of a camera path, or for a boundary sample
// its kind bit and sample index (primary samples have neither kind bit).
inline constexpr uint64_t cameraKey(int camera) { return uint64_t(camera) << 40; }
inline constexpr uint64_t pixelKey(int camera, uint64_t pixelIndex) { return cameraKey(camera) | pixelIndex; }
inline constexpr uint64_t kPixelBoundaryKey = 1ull << 39;
inline constexpr uint64_t kSecondaryBoundaryKey = 1ull << 38;

// Purposes keep independent streams apart (camera sampling vs light sampling vs reuse).
enum RngPurpose : uint64_t {
    kPurposeCamera = 1,
    kPurposeLight = 2,
    kPurposeReuse = 3,
    kPurposeBoundary = 4,
};

}  // namespace psdr
