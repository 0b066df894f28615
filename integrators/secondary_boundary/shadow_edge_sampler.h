// Edge points p^B of multi-directional sampling (paper §5.2, step S.1): the mesh edges that can
// cast a shadow boundary, picked by length or — with the previous step's edge reservoirs as a
// guide — by Eq. 27, p_k ∝ (mean of r.w_sum/r.M over the reservoirs on edge k + ε)·‖e_k‖, then a
// uniform point on the edge.
//
// Skipping (exact: an excluded edge contributes nothing for any light path):
//  - flat edges (both faces in one plane) are silhouettes from no point;
//  - an edge is a silhouette from x0 iff its faces lie on one side of the plane through the edge
//    and x0; the two side tests are affine in x0, so when every corner of an emitter's convex
//    hull (its vertices, or its bounding box for large emitters) sees the faces on strictly
//    opposite sides in the same way, no point of that emitter does. Edges no emitter can see as a
//    silhouette are excluded.
// The caller builds none of this when no parameter moves geometry.
#pragma once
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>
#include <psdr/core/distribution.h>
#include <psdr/geometry/mesh_edges.h>
#include <psdr/reservoir/edge_reservoir_store.h>

namespace psdr {

struct ShadowEdgePoint {
    uint32_t edge;  // index into the sampler's edge list
    float u;        // x_B = (1 − u)·v0 + u·v1
    Vec3 position;
    float pdf;  // p(p^B) per unit length
};

// ε of Eq. 27 is given as the fraction of edge samples its term draws (by length alone), and
// converted each step to the absolute ε = f/(1 − f) · Σ_k mean_k·ℓ_k / Σ_k ℓ_k. An absolute ε has
// the units of the scene's radiance and no good default; relative to the mean weight it lets a
// mesh with a large total length of hidden edges take most samples back from the few edges that
// matter.
struct EdgeGuideOptions {
    bool enabled = true;   // Eq. 27 when a previous edge store exists; length alone otherwise
    float epsilon = 0.1f;  // the fraction f in (0, 1) of edge samples drawn by length
};

class ShadowEdgeSampler {
public:
    // `guide`: the previous step's edge reservoirs (null, or none with weight: sample by length
    // alone). An edge on which no guide reservoir lies has mean 0: only the ε term reaches it.
    ShadowEdgeSampler(const Scene& scene, std::span<const MeshEdge> edges, const EdgeReservoirStore* guide,
                      const EdgeGuideOptions& options);

    bool empty() const { return distribution_.empty(); }
    size_t size() const { return edges_.size(); }
    const MeshEdge& edge(uint32_t i) const { return edges_[i]; }
    std::optional<ShadowEdgePoint> sample(float u0, float u1) const;
    // The candidate edge with these end vertices, if it is one.
    std::optional<uint32_t> find(uint32_t shape, uint32_t v0, uint32_t v1) const;

private:
    const Scene& scene_;
    std::vector<MeshEdge> edges_;
    std::vector<float> lengths_;
    std::vector<std::unordered_map<uint64_t, uint32_t>> lookup_;  // per shape: (v0, v1) -> candidate
    Distribution1D distribution_;
};

}  // namespace psdr
