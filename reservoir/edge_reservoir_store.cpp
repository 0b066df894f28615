#include <psdr/reservoir/edge_reservoir_store.h>

namespace psdr {

void EdgeReservoirStore::update(const Scene& scene) {
    indexOfPoint_.clear();
    std::vector<Vec3> points;
    for (uint32_t slot = 0; slot < reservoirs_.size(); ++slot) {
        EdgeReservoir& r = reservoirs_[slot];
        if (!r.valid) continue;
        const std::vector<Vec3>& positions = scene.shapes.at(r.shape).mesh.positions;
        r.position = glm::mix(positions.at(r.v0), positions.at(r.v1), r.u);
        if (!isFinite(r.position)) continue;
        indexOfPoint_.push_back(slot);
        points.push_back(r.position);
    }
    index_ = PointIndex(std::move(points));
}

int EdgeReservoirStore::neighbours(const Vec3& position, int count, float radius, std::span<uint32_t> out) const {
    const int n = index_.nearest(position, count, radius, out);
    for (int i = 0; i < n; ++i) out[size_t(i)] = indexOfPoint_[out[size_t(i)]];
    return n;
}

}  // namespace psdr
