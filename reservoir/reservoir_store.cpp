#include <psdr/reservoir/reservoir_store.h>

#include <algorithm>

namespace psdr {

ReservoirStore::ReservoirStore() = default;
ReservoirStore::~ReservoirStore() = default;
ReservoirStore::ReservoirStore(ReservoirStore&&) noexcept = default;
ReservoirStore& ReservoirStore::operator=(ReservoirStore&&) noexcept = default;
ReservoirStore::ReservoirStore(size_t slots) : reservoirs_(slots) {}

void ReservoirStore::reset(size_t slots) {
    reservoirs_.assign(slots, StoredReservoir{});
    indexOfPoint_.clear();
    index_ = PointIndex();
    domain_ = nullptr;
}

void ReservoirStore::update(const Scene& scene, const RayTracer* domain) {
    domain_ = domain;
    indexOfPoint_.clear();
    std::vector<Vec3> points;
    for (uint32_t slot = 0; slot < reservoirs_.size(); ++slot) {
        StoredReservoir& r = reservoirs_[slot];
        if (!r.valid) continue;
        const SurfacePoint p = resolveSurfacePoint(scene, r.triangle, r.bary);
        r.position = p.position;
        r.normal = r.side * p.geometricNormal;
        if (!isFinite(r.position) || !isFinite(r.normal)) continue;
        indexOfPoint_.push_back(slot);
        points.push_back(r.position);
    }
    index_ = PointIndex(std::move(points));
}

int ReservoirStore::neighbours(const Vec3& position, const Vec3& normal, const NeighbourOptions& options,
                               float sceneRadius, std::span<uint32_t> out) const {
    constexpr int kMaxCandidates = 64;
    uint32_t points[kMaxCandidates];
    const int found = index_.nearest(position, options.count, options.radius * sceneRadius, points);
    int n = 0;
    for (int i = 0; i < found && n < int(out.size()); ++i) {
        const uint32_t slot = indexOfPoint_[points[i]];
        if (glm::dot(reservoirs_[slot].normal, normal) < options.normalThreshold) continue;
        out[size_t(n++)] = slot;
    }
    return n;
}

}  // namespace psdr
