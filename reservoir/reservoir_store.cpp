#include "reservoir/reservoir_store.h"

#include <nanoflann.hpp>

#include <algorithm>

namespace psdr {

// nanoflann's dataset adaptor over the valid reservoirs' positions.
struct PointCloud {
    const std::vector<StoredReservoir>* reservoirs;
    const std::vector<uint32_t>* slots;
    size_t kdtree_get_point_count() const { return slots->size(); }
    float kdtree_get_pt(size_t i, size_t dim) const { return (*reservoirs)[(*slots)[i]].position[int(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>, PointCloud, 3, uint32_t>;

struct ReservoirStore::Tree {
    PointCloud cloud;
    KdTree index;
    explicit Tree(PointCloud c) : cloud(c), index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) { index.buildIndex(); }
};

ReservoirStore::ReservoirStore() = default;
ReservoirStore::~ReservoirStore() = default;
ReservoirStore::ReservoirStore(ReservoirStore&&) noexcept = default;
ReservoirStore& ReservoirStore::operator=(ReservoirStore&&) noexcept = default;
ReservoirStore::ReservoirStore(size_t slots) : reservoirs_(slots) {}

void ReservoirStore::update(const Scene& scene) {
    indexOfPoint_.clear();
    for (uint32_t slot = 0; slot < reservoirs_.size(); ++slot) {
        StoredReservoir& r = reservoirs_[slot];
        if (!r.valid) continue;
        const SurfacePoint p = resolveSurfacePoint(scene, r.triangle, r.bary);
        r.position = p.position;
        r.normal = r.side * p.geometricNormal;
        if (isFinite(r.position) && isFinite(r.normal)) indexOfPoint_.push_back(slot);
    }
    tree_.reset();
    if (!indexOfPoint_.empty()) tree_ = std::make_unique<Tree>(PointCloud{&reservoirs_, &indexOfPoint_});
}

int ReservoirStore::neighbours(const Vec3& position, const Vec3& normal, const NeighbourOptions& options,
                               float sceneRadius, std::span<uint32_t> out) const {
    if (!tree_ || options.count <= 0) return 0;
    constexpr int kMaxCandidates = 64;
    const int k = std::min(options.count, kMaxCandidates);
    uint32_t points[kMaxCandidates];
    float distances[kMaxCandidates];
    const float query[3] = {position.x, position.y, position.z};
    const size_t found = tree_->index.knnSearch(query, size_t(k), points, distances);
    const float radius = options.radius * sceneRadius;
    int n = 0;
    for (size_t i = 0; i < found && n < int(out.size()); ++i) {
        if (distances[i] > radius * radius) continue;
        const uint32_t slot = indexOfPoint_[points[i]];
        if (glm::dot(reservoirs_[slot].normal, normal) < options.normalThreshold) continue;
        out[size_t(n++)] = slot;
    }
    return n;
}

}  // namespace psdr
