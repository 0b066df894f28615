// Closed-form references for tests: Lambert's polygon irradiance, and pixel averages over the
// floor z = 0 seen by a camera looking down at it.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include <psdr/core/camera.h>

namespace psdr::test {

// Irradiance at p (normal +z) from a Lambertian polygon of radiance L facing p:
// E = L/2 · |Σ_i θ_i · n·unit(r_i × r_{i+1})| (Lambert's formula).
inline double lambertIrradiance(const glm::dvec3& p, const std::vector<glm::dvec3>& polygon, double L) {
    double sum = 0.0;
    for (size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec3 a = glm::normalize(polygon[i] - p), b = glm::normalize(polygon[(i + 1) % polygon.size()] - p);
        const double theta = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
        sum += theta * glm::normalize(glm::cross(a, b)).z;
    }
    return 0.5 * L * std::abs(sum);
}

// The floor point seen through film point (sx, sy) of a camera looking down at z = 0.
inline glm::dvec3 floorPoint(const Camera& camera, float sx, float sy) {
    const Vec3 d = camera.direction(sx, sy);
    const float t = -camera.eye().z / d.z;
    return glm::dvec3(camera.eye() + t * d);
}

// Pixel average of a smooth function of the floor point, by a 6×6 grid over the pixel.
template <class F>
double pixelAverage(const Camera& camera, int x, int y, F f) {
    double sum = 0.0;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) sum += f(floorPoint(camera, x + (i + 0.5f) / 6, y + (j + 0.5f) / 6));
    return sum / 36.0;
}

// Per-pixel z-test accumulator: |z| must stay below a bound for every pixel, and mean z² near 1
// shows the standard errors are honest.
struct ZTest {
    double maxAbsZ = 0.0, sumZ2 = 0.0;
    int count = 0;
    void add(double estimate, double standardError, double reference) {
        const double z = (estimate - reference) / std::max(standardError, 1e-12);
        maxAbsZ = std::max(maxAbsZ, std::abs(z));
        sumZ2 += z * z;
        ++count;
    }
    double meanZ2() const { return sumZ2 / count; }
};

}  // namespace psdr::test
