// Float math shared by every layer: GLM vector types, constants and small helpers.
#pragma once
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>

namespace psdr {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;
using Color = glm::vec3;  // linear RGB radiance or reflectance

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;

// Scalar summary of an RGB value for sampling decisions (RIS targets, light power). The channel
// mean is zero exactly when all (non-negative) channels are, so no coloured light is ever missed.
inline float average(const Color& c) { return (c.x + c.y + c.z) * (1.0f / 3.0f); }
inline float luminance(const Color& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
inline bool isFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline float maxComponent(const Vec3& v) { return std::fmax(v.x, std::fmax(v.y, v.z)); }

// The largest coordinate magnitude ray tracing handles: Embree aborts on vertices near 1e20, and
// squared distances must stay finite in float.
inline constexpr float kMaxCoordinate = 1e18f;

// Orthonormal basis around a unit vector n (Duff et al. 2017), for local sampling frames.
inline void orthonormalBasis(const Vec3& n, Vec3& t, Vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = Vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = Vec3(c, sign + n.y * n.y * a, -n.y);
}

}  // namespace psdr
