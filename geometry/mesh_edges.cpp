#include <psdr/geometry/mesh_edges.h>

#include <algorithm>
#include <map>

namespace psdr {

std::vector<MeshEdge> buildEdges(const Scene& scene, const std::vector<uint32_t>& shapes) {
    std::vector<MeshEdge> edges;
    for (uint32_t s : shapes) {
        const TriangleMesh& mesh = scene.shapes[s].mesh;
        // Weld by exact object-space position: equal positions are one vertex of the topology.
        std::map<std::tuple<float, float, float>, uint32_t> canonical;
        std::vector<uint32_t> weld(mesh.objectPositions.size());
        for (uint32_t v = 0; v < weld.size(); ++v) {
            const Vec3& p = mesh.objectPositions[v];
            weld[v] = canonical.try_emplace({p.x, p.y, p.z}, v).first->second;
        }
        std::map<std::pair<uint32_t, uint32_t>, size_t> index;
        for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
            for (int c = 0; c < 3; ++c) {
                uint32_t a = weld[mesh.triangles[t][c]], b = weld[mesh.triangles[t][(c + 1) % 3]];
                const uint32_t opposite = weld[mesh.triangles[t][(c + 2) % 3]];
                if (a == b) continue;  // degenerate (zero-length) edge
                if (a > b) std::swap(a, b);
                auto [it, inserted] = index.try_emplace({a, b}, edges.size());
                if (inserted) {
                    edges.push_back(MeshEdge{s, a, b, t, MeshEdge::kNone, opposite});
                } else if (edges[it->second].isBoundary()) {
                    edges[it->second].face1 = t;
                    edges[it->second].opposite1 = opposite;
                }
                // A third face on one edge (non-manifold) is ignored: the first two define it.
            }
    }
    return edges;
}

bool isFlat(const TriangleMesh& mesh, const MeshEdge& edge) {
    if (edge.isBoundary()) return false;
    const Vec3 n = mesh.areaNormal(edge.face0);
    const Vec3 a = mesh.positions[edge.v0], w = mesh.positions[edge.opposite1];
    // The second face's free vertex lies in the first face's plane (relative to the edge scale).
    const float scale = glm::length(n) * glm::length(w - a);
    return std::abs(glm::dot(n, w - a)) <= 1e-6f * scale;
}

}  // namespace psdr
