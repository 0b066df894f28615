// Pixel-boundary paths (paper §6, docs/derivations.md §3.2): the box filter jumps at pixel borders,
// which are fixed in film space, so material points crossing them carry radiance from one pixel
// into its neighbour. Border points are sampled uniformly over all pixel borders (image border
// included, where the neighbour is outside and receives nothing); the visible surface is the same
// on both sides, and its motion is the material point's own film motion.
#pragma once
#include <psdr/integrators/boundary/boundary_sample.h>

namespace psdr {

class PixelBoundarySampler {
public:
    PixelBoundarySampler(const PathSampler& paths, const PassContext& pass, const Camera& camera, int sampleCount);

    // Sample i of `sampleCount` (keyed by the pass's seed, frame and camera, and i).
    std::optional<BoundarySample> sample(uint32_t i, PassStatistics& count) const;
    // Z-order code of sample i's film point: where its path is traced and reuses.
    uint32_t orderKey(uint32_t i) const;

private:
    // A point on a pixel border: `normal` is the outward normal of pixel `inside` there, `outside`
    // the pixel across (−1 off the film).
    struct BorderPoint {
        Vec2 film, normal;
        int inside, outside;
    };
    BorderPoint borderPoint(uint32_t i) const;

    const PathSampler& paths_;
    const PassContext& pass_;
    const Camera& camera_;
    uint64_t view_;
    int sampleCount_;
    double verticalLength_, totalLength_;
};

}  // namespace psdr
