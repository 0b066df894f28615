#include <psdr/core/envmap.h>

#include <algorithm>
#include <cmath>

namespace psdr {

EnvironmentMap::EnvironmentMap(std::shared_ptr<Image> image, float scale, float rotateDegrees)
    : image_(std::move(image)), scale_(scale), rotateDegrees_(rotateDegrees) {
    cosRot_ = std::cos(glm::radians(rotateDegrees));
    sinRot_ = std::sin(glm::radians(rotateDegrees));
    const int w = image_->width(), h = image_->height();
    std::vector<float> weights(size_t(w) * h);
    double sum = 0.0;
    for (int y = 0; y < h; ++y) {
        const float sinTheta = std::sin(kPi * (float(y) + 0.5f) / float(h));
        for (int x = 0; x < w; ++x) {
            // Average rather than luminance so that a channel-pure texel is never left unsampled.
            const float a = average((*image_)(x, y)) * scale_;
            weights[size_t(y) * w + x] = a * sinTheta;
            sum += double(a) * sinTheta;
        }
    }
    distribution_ = Distribution2D(weights, w, h);
    // ∫ L dω ≈ Σ L sinθ ΔθΔφ with ΔθΔφ = 2π²/(w h).
    power_ = float(sum * 2.0 * double(kPi) * double(kPi) / (double(w) * h));
}

Vec2 EnvironmentMap::directionToUV(const Vec3& d) const {
    // Undo the rotation about +y, then θ from +y, φ from −z towards +x.
    const float x = cosRot_ * d.x - sinRot_ * d.z;
    const float z = sinRot_ * d.x + cosRot_ * d.z;
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    float phi = std::atan2(x, -z);  // (−π, π], 0 at −z
    return Vec2(phi / (2.0f * kPi) + 0.5f, theta / kPi);
}

Vec3 EnvironmentMap::uvToDirection(Vec2 uv) const {
    const float phi = (uv.x - 0.5f) * 2.0f * kPi, theta = uv.y * kPi;
    const float s = std::sin(theta);
    const float x = s * std::sin(phi), z = -s * std::cos(phi);
    return Vec3(cosRot_ * x + sinRot_ * z, std::cos(theta), -sinRot_ * x + cosRot_ * z);
}

Color EnvironmentMap::eval(const Vec3& d) const {
    const Vec2 uv = directionToUV(d);
    const int w = image_->width(), h = image_->height();
    const int x = std::clamp(int(uv.x * float(w)), 0, w - 1), y = std::clamp(int(uv.y * float(h)), 0, h - 1);
    return (*image_)(x, y) * scale_;
}

Vec3 EnvironmentMap::sample(Vec2 u, float* pdf) const {
    float pdfUV = 0.0f;
    const Vec2 uv = distribution_.sample(u, &pdfUV);
    const float sinTheta = std::sin(uv.y * kPi);
    // dω = sinθ dθ dφ = 2π² sinθ du dv
    *pdf = sinTheta > 0.0f ? pdfUV / (2.0f * kPi * kPi * sinTheta) : 0.0f;
    return uvToDirection(uv);
}

float EnvironmentMap::pdf(const Vec3& d) const {
    const Vec2 uv = directionToUV(d);
    const float sinTheta = std::sin(uv.y * kPi);
    return sinTheta > 0.0f ? distribution_.pdf(uv) / (2.0f * kPi * kPi * sinTheta) : 0.0f;
}

}  // namespace psdr
