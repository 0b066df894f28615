#include <psdr/integrators/reparam/occluder_selection.h>

namespace psdr {

bool tangentPlaneHides(const Vec3& origin, const AuxiliaryHit& a, const AuxiliaryHit& b) {
    const float sideOfOrigin = glm::dot(a.normal, origin - a.position);
    const float sideOfB = glm::dot(a.normal, b.position - a.position);
    return sideOfOrigin * sideOfB < 0.0f;
}

int selectOccluder(const Vec3& origin, std::span<const AuxiliaryHit> hits) {
    if (hits.empty()) return -1;
    auto direction = [&](size_t i) { return glm::normalize(hits[i].position - origin); };
    auto distance2 = [&](size_t i) { return glm::dot(hits[i].position - origin, hits[i].position - origin); };
    // The closest pair (in direction) of hits on different objects brackets a discontinuity most
    // tightly, so the occluder point chosen from it lies near the silhouette.
    int a = -1, b = -1;
    float closest = -2.0f;
    for (size_t i = 0; i < hits.size(); ++i)
        for (size_t j = i + 1; j < hits.size(); ++j)
            if (hits[i].object != hits[j].object && glm::dot(direction(i), direction(j)) > closest) {
                closest = glm::dot(direction(i), direction(j));
                a = int(i), b = int(j);
            }
    if (a < 0) {
        int nearest = 0;
        for (size_t i = 1; i < hits.size(); ++i)
            if (distance2(i) < distance2(size_t(nearest))) nearest = int(i);
        return nearest;
    }
    const bool aHidesB = tangentPlaneHides(origin, hits[size_t(a)], hits[size_t(b)]);
    const bool bHidesA = tangentPlaneHides(origin, hits[size_t(b)], hits[size_t(a)]);
    if (aHidesB != bHidesA) return aHidesB ? a : b;
    return distance2(size_t(a)) <= distance2(size_t(b)) ? a : b;
}

}  // namespace psdr
