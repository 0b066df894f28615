#include <psdr/apps/optimize/triangle_guard.h>

namespace psdr {
namespace {

glm::dvec3 areaNormal(std::span<const float> xyz, const glm::uvec3& t) {
    auto p = [&](int corner) {
        const size_t v = 3 * size_t(t[corner]);
        return glm::dvec3(xyz[v], xyz[v + 1], xyz[v + 2]);
    };
    return glm::cross(p(1) - p(0), p(2) - p(0));
}

}  // namespace

TriangleGuard::TriangleGuard(std::span<const Vec3> startPositions, std::vector<glm::uvec3> triangles)
    : triangles_(std::move(triangles)) {
    const std::span<const float> xyz(reinterpret_cast<const float*>(startPositions.data()), 3 * startPositions.size());
    for (const glm::uvec3& t : triangles_) startAreaNormals_.push_back(areaNormal(xyz, t));
}

TriangleIssues TriangleGuard::check(std::span<const float> xyz) const {
    TriangleIssues issues;
    for (size_t i = 0; i < triangles_.size(); ++i) {
        const glm::dvec3 start = startAreaNormals_[i], now = areaNormal(xyz, triangles_[i]);
        // Triangles that start degenerate have no normal to compare with and no area to lose.
        const double startLength = glm::length(start);
        if (startLength == 0.0) continue;
        if (!(glm::length(now) >= kDegenerateAreaFraction * startLength)) ++issues.degenerate;
        else if (glm::dot(now, start) < 0.0)
            ++issues.flipped;
    }
    return issues;
}

}  // namespace psdr
