// The source distribution p_c of light vertices shared by PT (B.1), RIS (B.2) and ReSTIR: pick an
// emitter triangle with probability proportional to its power and a uniform point on it, or
// (one-sample strategy) the environment map with probability Φ_env / (Φ_env + Φ_area).
#pragma once
#include <cstdint>
#include <limits>
#include <psdr/core/distribution.h>
#include <psdr/core/scene.h>

namespace psdr {

// A light vertex y as stored in reservoirs: a material point on an emitter triangle, or an
// environment direction kept as its envmap (u, v) so it never depends on the geometry.
struct LightSample {
    static constexpr uint32_t kEnvironment = std::numeric_limits<uint32_t>::max();
    uint32_t triangle = kEnvironment;  // global triangle id, or kEnvironment
    Vec2 coords{0.0f};                 // barycentrics (b1, b2), or envmap uv

    bool isEnvironment() const { return triangle == kEnvironment; }
};

// A light sample resolved on the current geometry.
struct LightVertex {
    bool atInfinity = false;
    Vec3 position{0.0f};   // on the emitter (finite lights)
    Vec3 direction{0.0f};  // towards the sky (environment)
    Vec3 normal{0.0f};     // unit geometric normal of the emitter triangle
    const AreaEmitter* emitter = nullptr;
};

// Built from the current geometry: rebuild it after emitters move or change.
class LightSampler {
public:
    LightSampler() = default;
    explicit LightSampler(const Scene& scene);

    // In a scene whose emitters all have zero power, every sample has pdf() 0.
    LightSample sample(float u0, float u1, float u2) const;
    // Density of sample() at y: area measure for triangles, solid angle for the environment.
    float pdf(const LightSample& y) const;
    LightVertex resolve(const LightSample& y) const;

    float environmentProbability() const { return environmentProbability_; }
    uint32_t emitterTriangleCount() const { return uint32_t(triangles_.size()); }

private:
    const Scene* scene_ = nullptr;
    std::vector<uint32_t> triangles_;      // global ids of emitter triangles
    std::vector<float> areaPdf_;           // per emitter triangle: P(triangle) / area
    std::vector<Vec3> normals_;            // per emitter triangle: unit geometric normal
    std::vector<int32_t> slotOfTriangle_;  // global id -> index in triangles_, or -1
    Distribution1D distribution_;
    float environmentProbability_ = 0.0f;
};

// Uniform point on a triangle as barycentrics (b1, b2) (square-root parameterisation).
inline Vec2 uniformTriangleBarycentrics(float u0, float u1) {
    const float s = std::sqrt(u0);
    return Vec2(s * (1.0f - u1), s * u1);
}

}  // namespace psdr
