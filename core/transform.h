// Shape transforms of the scene contract: a matrix, or M = T·R·S with a rotation given by axis and
// angle. The T/R/S parts are kept so that translate/rotate/scale can be scene parameters.
#pragma once
#include <optional>
#include <psdr/core/math.h>

namespace psdr {

struct Transform {
    // Set when the transform was given as translate/rotate/scale (the parameterisable form).
    Vec3 translate{0.0f};
    Vec3 axis{0.0f, 0.0f, 1.0f};
    float angleDegrees = 0.0f;
    Vec3 scale{1.0f};
    std::optional<Mat4> matrix;  // set when given as a matrix; then TRS is unused

    Mat4 toWorld() const;
    Vec3 applyPoint(const Vec3& p) const;
};

// Rotation by angle (radians) about a unit axis (Rodrigues).
Mat3 rotation(const Vec3& unitAxis, float angleRadians);

}  // namespace psdr
