#include <psdr/reservoir/point_index.h>

#include <nanoflann.hpp>

#include <algorithm>

namespace psdr {

// nanoflann's dataset adaptor.
struct PointCloud {
    const std::vector<Vec3>* points;
    size_t kdtree_get_point_count() const { return points->size(); }
    float kdtree_get_pt(size_t i, size_t dim) const { return (*points)[i][int(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>, PointCloud, 3, uint32_t>;

// On the heap with its points, so moving a PointIndex never invalidates the adaptor's pointer.
struct PointIndex::Tree {
    std::vector<Vec3> points;
    PointCloud cloud{&points};
    KdTree index;
    explicit Tree(std::vector<Vec3> p)
        : points(std::move(p)), index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
        index.buildIndex();
    }
};

PointIndex::PointIndex() = default;
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

PointIndex::PointIndex(std::vector<Vec3> points) {
    if (!points.empty()) tree_ = std::make_unique<Tree>(std::move(points));
}

int PointIndex::nearest(const Vec3& query, int k, float radius, std::span<uint32_t> out) const {
    if (!tree_ || k <= 0) return 0;
    constexpr int kMaxCandidates = 64;
    k = std::min({k, kMaxCandidates, int(out.size())});
    uint32_t points[kMaxCandidates];
    float distances[kMaxCandidates];
    const float q[3] = {query.x, query.y, query.z};
    const size_t found = tree_->index.knnSearch(q, size_t(k), points, distances);
    int n = 0;
    for (size_t i = 0; i < found; ++i)
        if (distances[i] <= radius * radius) out[size_t(n++)] = points[i];
    return n;
}

}  // namespace psdr
