// Edge reservoirs of the secondary boundary (paper §5.2, Algorithm 6; "edgeResvr" of Algorithm 7):
// each keeps its edge point p^B as (shape, edge end vertices, parameter along the edge), so it
// follows moving geometry, the light vertex r.y, and the receiver point p1 its path reached (for
// the multi-view forwarding of Algorithm 8). update() re-evaluates p^B on the current geometry
// and rebuilds the k-d tree used to pick neighbours (PickNeighbors on p^B, not on p1).
#pragma once
#include <span>
#include <vector>
#include <psdr/core/light_sampler.h>
#include <psdr/reservoir/point_index.h>

namespace psdr {

struct EdgeReservoir {
    bool valid = false;
    uint32_t shape = 0, v0 = 0, v1 = 0;  // the edge, by vertex indices of the shape's mesh (v0 < v1)
    float u = 0.0f;                      // p^B = (1 − u)·v0 + u·v1
    LightSample y{};
    float W = 0.0f, M = 0.0f;
    float meanWeight = 0.0f;        // w_sum/M of its own streaming RIS: the edge guide of Eq. 27
    float edgePdf = 0.0f;           // p(p^B) it was drawn with (per unit length)
    bool reachedReceiver = false;   // p1 found (the path may still miss the camera)
    uint32_t receiverTriangle = 0;  // p1 as a material point
    Vec2 receiverBary{0.0f};
    Vec3 position{0.0f};  // p^B on the current geometry, set by update()
};

class EdgeReservoirStore {
public:
    EdgeReservoirStore() = default;
    explicit EdgeReservoirStore(size_t slots) : reservoirs_(slots) {}
    // Empties the store to `slots` empty reservoirs, keeping its memory (as ReservoirStore::reset).
    void reset(size_t slots) {
        reservoirs_.assign(slots, EdgeReservoir{});
        indexOfPoint_.clear();
        index_ = PointIndex();
    }

    size_t size() const { return reservoirs_.size(); }
    size_t validCount() const { return indexOfPoint_.size(); }
    EdgeReservoir& operator[](size_t slot) { return reservoirs_[slot]; }
    const EdgeReservoir& operator[](size_t slot) const { return reservoirs_[slot]; }
    std::span<const EdgeReservoir> reservoirs() const { return reservoirs_; }

    // Recomputes every valid reservoir's p^B on the scene's current geometry, rebuilds the tree.
    void update(const Scene& scene);

    // Up to `count` nearest valid reservoirs within `radius` of p^B; writes slots, returns how many.
    int neighbours(const Vec3& position, int count, float radius, std::span<uint32_t> out) const;

private:
    std::vector<EdgeReservoir> reservoirs_;
    std::vector<uint32_t> indexOfPoint_;  // k-d tree point -> slot
    PointIndex index_;
};

}  // namespace psdr
