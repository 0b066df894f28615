#include <psdr/core/transform.h>

namespace psdr {

Mat3 rotation(const Vec3& a, float angle) {
    const float c = std::cos(angle), s = std::sin(angle), k = 1.0f - c;
    // Column-major (GLM): m[col][row].
    Mat3 m;
    m[0] = Vec3(c + a.x * a.x * k, a.y * a.x * k + a.z * s, a.z * a.x * k - a.y * s);
    m[1] = Vec3(a.x * a.y * k - a.z * s, c + a.y * a.y * k, a.z * a.y * k + a.x * s);
    m[2] = Vec3(a.x * a.z * k + a.y * s, a.y * a.z * k - a.x * s, c + a.z * a.z * k);
    return m;
}

Mat4 Transform::toWorld() const {
    if (matrix) return *matrix;
    const Mat3 rs = rotation(glm::normalize(axis), glm::radians(angleDegrees)) *
                    Mat3(Vec3(scale.x, 0, 0), Vec3(0, scale.y, 0), Vec3(0, 0, scale.z));
    Mat4 m(rs);
    m[3] = Vec4(translate, 1.0f);
    return m;
}

Vec3 Transform::applyPoint(const Vec3& p) const { return Vec3(toWorld() * Vec4(p, 1.0f)); }

}  // namespace psdr
