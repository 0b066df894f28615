// The reservoir store (paper §4.2-4.3): reservoirs of the previous gradient step or frame, kept on
// surfaces rather than in screen space. Each remembers its shading point r.p and light vertex r.y
// as (triangle id, barycentrics), so after every parameter update update() re-evaluates them on the
// current geometry (Fig. 2, updateInteriorReservoirs of Algorithm 4) and rebuilds the k-d tree
// (reservoir/point_index.h) used to pick spatiotemporal neighbours.
#pragma once
#include <memory>
#include <span>
#include <vector>
#include <psdr/core/light_sampler.h>
#include <psdr/core/surface_point.h>
#include <psdr/geometry/ray_tracer.h>
#include <psdr/reservoir/point_index.h>

namespace psdr {

struct StoredReservoir {
    bool valid = false;
    uint32_t triangle = 0;  // r.p as a material point
    Vec2 bary{0.0f};
    float side = 1.0f;  // +1 when the viewer was on the front of the triangle, −1 behind
    LightSample y{};
    float W = 0.0f, M = 0.0f;
    // Derived from the material coordinates by update():
    Vec3 position{0.0f};
    Vec3 normal{0.0f};  // unit, facing the viewer that created the reservoir
    // Where it was made (its target's domain, §3.2): the shading point and unit geometric normal
    // on the geometry of that pass; update() leaves them.
    Vec3 domainPosition{0.0f};
    Vec3 domainNormal{0.0f};
};

struct NeighbourOptions {
    int count = 4;                 // k nearest previous reservoirs
    float radius = 0.05f;          // in units of the scene's bounding radius
    float normalThreshold = 0.9f;  // reject neighbours with n·n_i below this (§4.3)
};

class ReservoirStore {
public:
    ReservoirStore();
    ~ReservoirStore();
    ReservoirStore(ReservoirStore&&) noexcept;
    ReservoirStore& operator=(ReservoirStore&&) noexcept;

    // A store of `slots` empty reservoirs (one per pixel sample of a pass).
    explicit ReservoirStore(size_t slots);
    // Empties the store to `slots` empty reservoirs, keeping its memory: a frame sequence refills
    // the same two stores, and a fresh allocation per frame cost its page faults.
    void reset(size_t slots);

    size_t size() const { return reservoirs_.size(); }
    size_t validCount() const { return indexOfPoint_.size(); }
    StoredReservoir& operator[](size_t slot) { return reservoirs_[slot]; }
    const StoredReservoir& operator[](size_t slot) const { return reservoirs_[slot]; }
    std::span<const StoredReservoir> reservoirs() const { return reservoirs_; }

    // Recomputes every valid reservoir's position and normal from its material coordinates on the
    // scene's current geometry and rebuilds the k-d tree. `domain`, when given, is a tracer over the
    // geometry the reservoirs were made on (after a parameter update: the previous one); reuse
    // then evaluates the neighbours' targets there, as unbiased temporal reuse needs (§3.2).
    void update(const Scene& scene, const RayTracer* domain = nullptr);
    const RayTracer* domain() const { return domain_; }

    // Up to options.count nearest valid reservoirs within the radius whose normal agrees with
    // `normal`; writes slots into out and returns how many (deterministic for a given store).
    int neighbours(const Vec3& position, const Vec3& normal, const NeighbourOptions& options, float sceneRadius,
                   std::span<uint32_t> out) const;

private:
    std::vector<StoredReservoir> reservoirs_;
    std::vector<uint32_t> indexOfPoint_;  // k-d tree point -> slot
    PointIndex index_;
    const RayTracer* domain_ = nullptr;
};

}  // namespace psdr
