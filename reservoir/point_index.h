// A k-d tree over points, the nearest-neighbour search of PickNeighbors (§4.2, §5.2) shared by the
// interior and edge reservoir stores. The search is exact: the k nearest points within the radius.
#pragma once
#include <memory>
#include <span>
#include <vector>
#include <psdr/core/math.h>

namespace psdr {

class PointIndex {
public:
    PointIndex();
    explicit PointIndex(std::vector<Vec3> points);
    ~PointIndex();
    PointIndex(PointIndex&&) noexcept;
    PointIndex& operator=(PointIndex&&) noexcept;

    bool empty() const { return !tree_; }
    // Up to k nearest points within `radius`, closest first (ties in index order); writes their
    // indices into out and returns how many.
    int nearest(const Vec3& query, int k, float radius, std::span<uint32_t> out) const;

private:
    struct Tree;
    std::unique_ptr<Tree> tree_;
};

}  // namespace psdr
