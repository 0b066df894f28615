// Pinhole camera of the scene contract (docs/design.md): film point (sx, sy) in [0,W]x[0,H], y = 0
// at the top row, pixel value = box-filtered average of radiance over the pixel square.
#pragma once
#include <optional>
#include <psdr/core/math.h>

namespace psdr {

// The largest film side the loaders and --resolution accept.
inline constexpr int kMaxFilmSide = 16384;

class Camera {
public:
    Camera() = default;
    Camera(Vec3 eye, Vec3 target, Vec3 up, float fovYDegrees, int width, int height);
    // The same view on a film of another size (the vertical field of view is kept).
    Camera withFilmSize(int width, int height) const {
        return Camera(eye_, eye_ + forward_, up_, fovYDegrees_, width, height);
    }

    int width() const { return width_; }
    int height() const { return height_; }
    const Vec3& eye() const { return eye_; }
    const Vec3& forward() const { return forward_; }
    const Vec3& right() const { return right_; }
    const Vec3& up() const { return up_; }
    float fovYDegrees() const { return fovYDegrees_; }
    float tanHalfFov() const { return tanHalfFov_; }

    // Unit direction through film point (sx, sy):
    // normalize(f + ((2sx/W - 1)·t·W/H)·r + ((1 - 2sy/H)·t)·u).
    Vec3 direction(float sx, float sy) const;

    // Film point of a world point in front of the camera (the inverse of direction()).
    std::optional<Vec2> project(const Vec3& point) const;

    // Film-area to solid-angle factor of docs/derivations.md §1: ds = (H/2t)^2 / cos^3(θc) dω.
    float filmDensity(const Vec3& unitDirection) const;

private:
    Vec3 eye_{0.0f}, forward_{0.0f, 0.0f, -1.0f}, right_{1.0f, 0.0f, 0.0f}, up_{0.0f, 1.0f, 0.0f};
    float fovYDegrees_ = 40.0f, tanHalfFov_ = 0.0f, aspect_ = 1.0f;
    int width_ = 0, height_ = 0;
};

}  // namespace psdr
