// Ray queries against the scene through Embree: one device, one Embree scene holding every shape as
// a triangle geometry over shared vertex buffers, so moving vertices only needs a refit.
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <psdr/core/scene.h>

namespace psdr {

struct Ray {
    Vec3 origin;
    Vec3 direction;  // need not be unit; t is in units of |direction|
    float tnear = 0.0f;
    float tfar = std::numeric_limits<float>::infinity();
};

// Closest hit as a material point: (global triangle id, barycentrics (b1, b2)) and distance t.
struct Hit {
    uint32_t triangle;
    Vec2 bary;
    float t;
};

class RayTracer {
public:
    explicit RayTracer(const Scene& scene);
    ~RayTracer();
    RayTracer(const RayTracer&) = delete;
    RayTracer& operator=(const RayTracer&) = delete;

    std::optional<Hit> intersect(const Ray& ray) const;
    bool occluded(const Ray& ray) const;

    // 8-wide packet queries (Embree's rtcIntersect8/rtcOccluded8); lanes with valid[i] == 0 are
    // ignored. Used where coherent batches pay off (camera rays of a tile).
    void intersect8(const int valid[8], const Ray rays[8], std::optional<Hit> hits[8]) const;
    void occluded8(const int valid[8], const Ray rays[8], bool occluded[8]) const;

    // After Scene::updateGeometry(): copies the new world positions and refits the BVH
    // (RTC_BUILD_QUALITY_REFIT keeps the topology and only updates bounds).
    void updateGeometry();

    // Offset for spawning rays off surfaces, relative to the scene's size.
    float epsilon() const { return epsilon_; }
    static float epsilonFor(const Scene& scene) { return 1e-5f * std::max(scene.bounds().radius(), 1e-3f); }
    // Shadow ray between two surface points (both ends shortened by epsilon).
    Ray segment(const Vec3& from, const Vec3& to) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    float epsilon_;
};

// Why rays would go wrong in this scene, one line each (empty when they do not): coordinates so
// far from the origin that floats are coarser than the ray offset (rays hit the surface they
// leave), or an offset above a tenth of the smallest emitter (one far or huge shape inflates it
// until rays skip what is near their start). Either makes the image dark or black without any
// other sign.
std::vector<std::string> precisionWarnings(const Scene& scene);

}  // namespace psdr
