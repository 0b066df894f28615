#include <psdr/integrators/secondary_boundary/shadow_edge_sampler.h>

#include <array>
#include <psdr/core/error.h>

namespace psdr {
namespace {

// Points whose convex hull contains an emitter shape: its vertices, or its bounding box corners.
std::vector<Vec3> emitterHull(const TriangleMesh& mesh) {
    if (mesh.positions.size() <= 8) return mesh.positions;
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const Vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    std::vector<Vec3> corners;
    for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    return corners;
}

// Can some point of the hull see the edge as a silhouette? Side of face f's free vertex w_f
// relative to the plane through the edge and x: det[a − x, e, w_f − a], affine in x.
bool canBeSilhouette(const TriangleMesh& mesh, const MeshEdge& edge, const std::vector<Vec3>& hull) {
    if (edge.isBoundary()) return true;
    const Vec3 a = mesh.positions[edge.v0], e = mesh.positions[edge.v1] - a;
    const Vec3 w0 = mesh.positions[edge.opposite0] - a, w1 = mesh.positions[edge.opposite1] - a;
    int pattern = 0;  // +1: (+, −) at every corner so far, −1: (−, +)
    for (const Vec3& x : hull) {
        const Vec3 n = glm::cross(a - x, e);
        const float g0 = glm::dot(n, w0), g1 = glm::dot(n, w1);
        const int corner = g0 > 0.0f && g1 < 0.0f ? 1 : g0 < 0.0f && g1 > 0.0f ? -1 : 0;
        if (corner == 0 || (pattern != 0 && corner != pattern)) return true;
        pattern = corner;
    }
    return false;
}

uint64_t edgeKey(uint32_t v0, uint32_t v1) { return uint64_t(v0) << 32 | v1; }

}  // namespace

ShadowEdgeSampler::ShadowEdgeSampler(const Scene& scene, std::span<const MeshEdge> edges,
                                     const EdgeReservoirStore* guide, const EdgeGuideOptions& options)
    : scene_(scene), lookup_(scene.shapes.size()) {
    if (options.enabled && !(options.epsilon > 0.0f && options.epsilon < 1.0f))
        fail("", "--edge-epsilon", "must lie in (0, 1): it is the fraction of edge samples drawn by length");
    std::vector<std::vector<Vec3>> hulls;
    for (const Shape& shape : scene.shapes)
        if (shape.emitter >= 0) hulls.push_back(emitterHull(shape.mesh));
    for (const MeshEdge& e : edges) {
        const TriangleMesh& mesh = scene.shapes[e.shape].mesh;
        const float length = glm::length(mesh.positions[e.v1] - mesh.positions[e.v0]);
        if (!(length > 0.0f) || isFlat(mesh, e)) continue;
        bool silhouette = false;
        for (const std::vector<Vec3>& hull : hulls) silhouette = silhouette || canBeSilhouette(mesh, e, hull);
        if (!silhouette) continue;
        lookup_[e.shape].try_emplace(edgeKey(e.v0, e.v1), uint32_t(edges_.size()));
        edges_.push_back(e);
        lengths_.push_back(length);
    }

    std::vector<float> weights = lengths_;
    if (guide && options.enabled) {
        // Eq. 27's mean r.w_sum/r.M per edge, shrunk towards a prior by one pseudo-reservoir: the
        // mean weight per unit length over all edges, estimated from every guide reservoir
        // weighted by 1/p(p^B) (the guide's own samples are concentrated on bright edges, so their
        // plain average would overrate edges nobody has looked at). An edge without reservoirs
        // gets the prior: length sampling at the right scale.
        std::vector<double> sum(edges_.size(), 0.0);
        std::vector<uint32_t> count(edges_.size(), 0);
        double weighted = 0.0, inverseDensity = 0.0;
        for (const EdgeReservoir& r : guide->reservoirs()) {
            if (!r.valid || !std::isfinite(r.meanWeight) || !(r.edgePdf > 0.0f)) continue;
            weighted += double(r.meanWeight) / r.edgePdf;
            inverseDensity += 1.0 / double(r.edgePdf);
            if (const std::optional<uint32_t> k = find(r.shape, r.v0, r.v1)) {
                sum[*k] += r.meanWeight;
                ++count[*k];
            }
        }
        const double prior = inverseDensity > 0.0 ? weighted / inverseDensity : 0.0;
        double guided = 0.0, length = 0.0;
        for (size_t k = 0; k < edges_.size(); ++k) {
            sum[k] = (sum[k] + prior) / double(count[k] + 1);
            guided += sum[k] * lengths_[k];
            length += lengths_[k];
        }
        // ε such that its term draws the fraction f of the samples: ε·Σℓ = f/(1−f)·Σ mean_k·ℓ_k.
        const double f = double(options.epsilon);
        const double epsilon = f / (1.0 - f) * guided / length;
        if (guided > 0.0)
            for (size_t k = 0; k < edges_.size(); ++k) weights[k] = float((sum[k] + epsilon) * lengths_[k]);
    }
    distribution_ = Distribution1D(weights);
}

std::optional<ShadowEdgePoint> ShadowEdgeSampler::sample(float u0, float u1) const {
    if (empty()) return std::nullopt;
    const size_t k = distribution_.sample(u0);
    const MeshEdge& e = edges_[k];
    const TriangleMesh& mesh = scene_.shapes[e.shape].mesh;
    return ShadowEdgePoint{uint32_t(k), u1, glm::mix(mesh.positions[e.v0], mesh.positions[e.v1], u1),
                           distribution_.probability(k) / lengths_[k]};
}

std::optional<uint32_t> ShadowEdgeSampler::find(uint32_t shape, uint32_t v0, uint32_t v1) const {
    if (shape >= lookup_.size()) return std::nullopt;
    const auto it = lookup_[shape].find(edgeKey(v0, v1));
    if (it == lookup_[shape].end()) return std::nullopt;
    return it->second;
}

}  // namespace psdr
