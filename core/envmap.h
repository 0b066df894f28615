// Environment emitter: a lat-long (equirectangular) radiance image at infinity, importance
// sampled by luminance × sin θ. Directions: y is up; image row 0 is the zenith (θ = 0) and the
// image centre column looks along −z, u increasing towards +x; `rotate` turns the map about +y.
#pragma once
#include <memory>
#include <psdr/core/distribution.h>
#include <psdr/core/image.h>

namespace psdr {

class EnvironmentMap {
public:
    EnvironmentMap(std::shared_ptr<Image> image, float scale, float rotateDegrees);

    const Image& image() const { return *image_; }
    float scale() const { return scale_; }
    float rotateDegrees() const { return rotateDegrees_; }

    // Radiance arriving from direction d (unit, pointing away from the scene towards the sky).
    Color eval(const Vec3& d) const;
    // Samples a direction with density (solid angle) *pdf, proportional to luminance·sinθ per texel.
    Vec3 sample(Vec2 u, float* pdf) const;
    float pdf(const Vec3& d) const;
    // Rough total power proxy (mean radiance × 4π) for choosing between envmap and area lights.
    float power() const { return power_; }

    Vec2 directionToUV(const Vec3& d) const;
    Vec3 uvToDirection(Vec2 uv) const;

private:
    std::shared_ptr<Image> image_;
    float scale_, rotateDegrees_, cosRot_, sinRot_;
    Distribution2D distribution_;
    float power_ = 0.0f;
};

}  // namespace psdr
