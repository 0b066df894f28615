// The edges of a mesh's welded topology, shared by every boundary term: primary-boundary
// silhouettes from the camera (§5.1) and secondary-boundary shadow edges (§5.2). Topology comes
// from welded positions, so meshes with duplicated vertices (uv seams, flat-shaded exports) grow
// no spurious boundary edges.
#pragma once
#include <cstdint>
#include <vector>
#include <psdr/core/scene.h>

namespace psdr {

// An edge with up to two adjacent triangles and, for each, the vertex not on the edge.
struct MeshEdge {
    static constexpr uint32_t kNone = UINT32_MAX;
    uint32_t shape;
    uint32_t v0, v1;                                // vertex indices (of the shape's mesh)
    uint32_t face0, face1 = kNone;                  // local triangle indices; face1 absent on boundary edges
    uint32_t opposite0 = kNone, opposite1 = kNone;  // third vertex of face0 / face1

    bool isBoundary() const { return face1 == kNone; }
};

// Welded edge lists of the given shapes, in shape order then first-seen order (deterministic).
std::vector<MeshEdge> buildEdges(const Scene& scene, const std::vector<uint32_t>& shapes);

// Both faces in one plane: such an edge is a silhouette from no point of space.
bool isFlat(const TriangleMesh& mesh, const MeshEdge& edge);

}  // namespace psdr
