// Silhouettes in the image plane (Li et al. 2018 edge sampling, paper §5.1): the mesh edges that
// are contours seen from the camera centre — boundary edges, and edges whose two faces face
// opposite ways — projected onto the film, clipped to it, and sampled by projected length.
// Topology comes from welded positions, so meshes with duplicated vertices (uv seams,
// flat-shaded exports) grow no spurious boundary edges; flat edges are never contours.
#pragma once
#include <optional>
#include <span>
#include <vector>
#include <psdr/core/distribution.h>
#include <psdr/core/scene.h>
#include <psdr/geometry/mesh_edges.h>

namespace psdr {

struct SilhouetteSample {
    uint32_t edge;      // index into the sampler's edge list
    float u;            // parameter along the 3D edge: x_B = (1 − u)·v0 + u·v1
    Vec2 film;          // the sampled film point (the projection of x_B)
    Vec2 occluderSide;  // unit film normal of the projected edge pointing to the occluder's side
    float pdf;          // per unit film length
};

class SilhouetteSampler {
public:
    // `edges` must outlive the sampler (the scene's edge list).
    SilhouetteSampler(const Scene& scene, const Camera& camera, std::span<const MeshEdge> edges);

    bool empty() const { return distribution_.empty(); }
    size_t silhouetteCount() const { return silhouettes_.size(); }
    double totalLength() const { return distribution_.total(); }
    const MeshEdge& edge(uint32_t i) const { return edges_[i]; }
    std::optional<SilhouetteSample> sample(float u0, float u1) const;

private:
    struct Projected {
        uint32_t edge;
        Vec2 a, b;     // clipped film segment
        float ua, ub;  // 3D edge parameters of its ends
        Vec2 occluderSide;
    };
    const Scene& scene_;
    const Camera& camera_;
    std::span<const MeshEdge> edges_;
    std::vector<Projected> silhouettes_;
    Distribution1D distribution_;
};

}  // namespace psdr
