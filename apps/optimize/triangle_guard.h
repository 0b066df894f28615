// Watches the triangles of a vertex parameter across parameter updates (a shape optimisation
// aid): a triangle is flipped when its normal points against its start normal, and
// degenerate when its area fell below kDegenerateAreaFraction of its start area. The loop reports
// them and carries on; the renderer drops the non-finite paths such triangles may produce.
#pragma once
#include <span>
#include <vector>
#include <psdr/core/math.h>

namespace psdr {

struct TriangleIssues {
    size_t flipped = 0;     // normal reversed since the start (and not degenerate)
    size_t degenerate = 0;  // area below kDegenerateAreaFraction of the start area
    bool operator==(const TriangleIssues&) const = default;
    bool any() const { return flipped + degenerate > 0; }
};

class TriangleGuard {
public:
    static constexpr double kDegenerateAreaFraction = 1e-4;

    TriangleGuard(std::span<const Vec3> startPositions, std::vector<glm::uvec3> triangles);

    size_t triangleCount() const { return triangles_.size(); }
    // Checks positions given as 3 floats per vertex (the parameter's values).
    TriangleIssues check(std::span<const float> xyz) const;

private:
    std::vector<glm::uvec3> triangles_;
    std::vector<glm::dvec3> startAreaNormals_;  // (v1 − v0) × (v2 − v0): twice the area along the normal
};

}  // namespace psdr
