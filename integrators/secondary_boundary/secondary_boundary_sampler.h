// Secondary-boundary paths (paper §5.2, Algorithm 6): an edge point p^B (Eq. 27 with edge
// reservoirs as the guide), its light vertex p0 by PT (p_c), streaming RIS with p̂ = F_bnd
// (Eq. 24, the gradient factor left out) or RIS with spatiotemporal reuse of the previous step's
// edge reservoirs (neighbours picked on p^B, Algorithm 3), then x1 and the pixel (S.2-S.3).
// Each sample gives a BoundarySample whose weight is F_bnd·r.W / (p(p^B)·N_snd) (Eq. 25; PT:
// 1/p_c instead of r.W) and, with RIS, its edge reservoir for the next step.
#pragma once
#include <psdr/integrators/boundary/boundary_sample.h>
#include <psdr/integrators/forward/path_sample.h>
#include <psdr/integrators/secondary_boundary/secondary_path.h>
#include <psdr/integrators/secondary_boundary/shadow_edge_sampler.h>

namespace psdr {

class SecondaryBoundarySampler {
public:
    // `previous`: the edge reservoirs to reuse (ReSTIR; null otherwise). `adjoint`: ∂L/∂I, the
    // factor of F_bnd in the RIS target (Eq. 24); null for derivative images (target f·J^B).
    SecondaryBoundarySampler(const PathSampler& paths, const PassContext& pass, const Camera& camera,
                             const ShadowEdgeSampler& edges, const EdgeReservoirStore* previous, const Image* adjoint,
                             int sampleCount);

    // Sample i of `sampleCount` (keyed by the pass's seed, frame and camera, and i). `reservoir`,
    // when given, receives the sample's edge reservoir (RIS and ReSTIR).
    std::optional<BoundarySample> sample(uint32_t i, PassStatistics& count, EdgeReservoir* reservoir = nullptr) const;
    // Z-order code of sample i's edge point p^B in the scene's box: where its edge reuse searches.
    uint32_t orderKey(uint32_t i) const;

private:
    // Sample i's random numbers; its first two place p^B.
    Rng stream(uint32_t i) const;
    std::optional<ShadowEdgePoint> edgePoint(Rng& rng) const;

    struct Candidate {
        SecondaryPath path;
        float target = 0.0f;
    };
    Candidate evaluate(const MeshEdge& edge, const Vec3& xB, const LightSample& y, PassStatistics& count) const;
    // Algorithm 3 over the previous step's edge reservoirs near p^B; `chosen` (the current
    // sample's path on entry) receives the path of the selected sample.
    Reservoir<LightSample> reuse(const ShadowEdgePoint& point, const Reservoir<LightSample>& current, Rng& rng,
                                 PassStatistics& count, Candidate& chosen) const;

    const PathSampler& paths_;
    const PassContext& pass_;
    const Camera& camera_;
    const ShadowEdgeSampler& edges_;
    const EdgeReservoirStore* previous_;
    const Image* adjoint_;
    uint64_t view_;
    int sampleCount_;
};

}  // namespace psdr
