// Primary-boundary paths (paper §5.1, Algorithm 5): Monte Carlo edge sampling of points on the
// silhouettes projected onto the film, the background just past the silhouette as the visible
// side, and its light vertex by RIS with spatiotemporal reuse of the interior reservoirs (no new
// reservoirs are stored, as in the paper). In material form the jump is the background's radiance
// and the velocity is the silhouette's film motion relative to the background's material
// (docs/derivations.md §3.1).
#pragma once
#include <psdr/geometry/silhouette.h>
#include <psdr/integrators/boundary/boundary_sample.h>

namespace psdr {

class PrimaryBoundarySampler {
public:
    // `camera` is the pass's camera (pass.camera of the scene's cameras).
    PrimaryBoundarySampler(const PathSampler& paths, const PassContext& pass, const Camera& camera,
                           const SilhouetteSampler& silhouettes, int sampleCount);

    // Sample i of `sampleCount` (keyed by the pass's seed, frame and camera, and i); nullopt when
    // the sampled silhouette point is hidden behind something else or nothing can be differentiated.
    std::optional<BoundarySample> sample(uint32_t i, PassStatistics& count) const;
    // Z-order code of sample i's film point: where its background path is traced and reuses.
    uint32_t orderKey(uint32_t i) const;

private:
    // The silhouette point of sample i.
    std::optional<SilhouetteSample> silhouettePoint(uint32_t i) const;

    const PathSampler& paths_;
    const PassContext& pass_;
    const Camera& camera_;
    const SilhouetteSampler& silhouettes_;
    uint64_t view_;
    int sampleCount_;
};

}  // namespace psdr
