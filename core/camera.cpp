#include <psdr/core/camera.h>

namespace psdr {

Camera::Camera(Vec3 eye, Vec3 target, Vec3 up, float fovYDegrees, int width, int height)
    : eye_(eye), fovYDegrees_(fovYDegrees), width_(width), height_(height) {
    forward_ = glm::normalize(target - eye);
    right_ = glm::normalize(glm::cross(forward_, up));
    up_ = glm::cross(right_, forward_);
    tanHalfFov_ = std::tan(glm::radians(fovYDegrees) * 0.5f);
    aspect_ = float(width) / float(height);
}

Vec3 Camera::direction(float sx, float sy) const {
    const float x = (2.0f * sx / float(width_) - 1.0f) * tanHalfFov_ * aspect_;
    const float y = (1.0f - 2.0f * sy / float(height_)) * tanHalfFov_;
    return glm::normalize(forward_ + x * right_ + y * up_);
}

std::optional<Vec2> Camera::project(const Vec3& point) const {
    const Vec3 d = point - eye_;
    const float z = glm::dot(d, forward_);
    if (!(z > 0.0f)) return std::nullopt;
    const float x = glm::dot(d, right_) / (z * tanHalfFov_ * aspect_);
    const float y = glm::dot(d, up_) / (z * tanHalfFov_);
    return Vec2((x + 1.0f) * 0.5f * float(width_), (1.0f - y) * 0.5f * float(height_));
}

float Camera::filmDensity(const Vec3& unitDirection) const {
    const float cosC = glm::dot(unitDirection, forward_);
    const float k = float(height_) / (2.0f * tanHalfFov_);
    return cosC > 0.0f ? k * k / (cosC * cosC * cosC) : 0.0f;
}

}  // namespace psdr
