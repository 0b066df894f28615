// Triangle meshes: positions welded by index as loaded, per-corner attributes (uv, normals) so
// seams never split the topology. World positions are derived from object positions and the
// shape's transform, and are what every estimator reads.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include <psdr/ad/vector.h>
#include <psdr/core/math.h>
#include <psdr/core/transform.h>

namespace psdr {

struct TriangleMesh {
    std::vector<Vec3> objectPositions;
    std::vector<glm::uvec3> triangles;
    std::vector<Vec2> cornerUVs;      // empty, or 3 per triangle
    std::vector<Vec3> cornerNormals;  // empty, or 3 per triangle (object space)
    bool useVertexNormals = false;    // shade with cornerNormals instead of the geometric normal

    Transform transform;
    std::vector<Vec3> positions;  // world space, = transform(objectPositions)

    // Displacement along the start normals (the `<shape>.displacement` parameter): once enabled,
    // objectPositions = base + height·direction, recomputed by updateWorldPositions().
    struct Displacement {
        std::vector<Vec3> base;        // object positions when enabled
        std::vector<Vec3> directions;  // unit area-weighted vertex normals, equal for welded duplicates
        std::vector<float> heights;    // the parameter, 0 when enabled
    };
    std::optional<Displacement> displacement;
    void enableDisplacement();

    size_t triangleCount() const { return triangles.size(); }
    void updateWorldPositions();

    Vec3 vertex(size_t tri, int corner) const { return positions[triangles[tri][corner]]; }
    // Unnormalised geometric normal: (v1 - v0) x (v2 - v0); its length is twice the area.
    Vec3 areaNormal(size_t tri) const;
    float area(size_t tri) const { return 0.5f * glm::length(areaNormal(tri)); }
    Vec2 uv(size_t tri, Vec2 bary) const;  // bary = (b1, b2), b0 = 1 - b1 - b2
    // The same on the tape, for barycentrics that move with θ (a ray point's); the corner uvs are fixed.
    template <class T>
    ad::Vec2<T> uv(size_t tri, const ad::Vec2<T>& bary) const {
        if (cornerUVs.empty()) return bary;
        const Vec2* c = &cornerUVs[3 * tri];
        const T b0 = T(1.0f) - bary.x - bary.y;
        return {b0 * c[0].x + bary.x * c[1].x + bary.y * c[2].x, b0 * c[0].y + bary.x * c[1].y + bary.y * c[2].y};
    }
    Vec3 point(size_t tri, Vec2 bary) const;
};

// Why a world-space point cannot be ray traced ("is not finite", "lies at (x, y, z), beyond ±1e18
// ..."), or empty when it can.
std::string coordinateProblem(const Vec3& p);
// Fails naming file and field at the first position that cannot be ray traced.
void checkWorldPositions(const std::vector<Vec3>& positions, const std::string& file, const std::string& field);

// The contract's procedural shapes, in object space.
TriangleMesh makeRectangle(float width, float height);
TriangleMesh makeDisk(float radius, int segments);
TriangleMesh makeCube(float size);
TriangleMesh makeSphere(float radius, int subdivisions);

}  // namespace psdr
