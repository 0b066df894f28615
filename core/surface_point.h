// A surface point resolved on the current geometry from its material coordinates
// (global triangle id, barycentrics): position, normals, uv, and what is there.
#pragma once
#include <psdr/core/scene.h>

namespace psdr {

struct SurfacePoint {
    uint32_t triangle = 0;
    Vec2 bary{0.0f};
    Vec3 position{0.0f};
    Vec3 geometricNormal{0.0f};  // unit, from the triangle's winding
    Vec3 shadingNormal{0.0f};    // unit; equals geometricNormal unless the mesh uses vertex normals
    Vec2 uv{0.0f};
    const DiffuseMaterial* material = nullptr;
    const AreaEmitter* emitter = nullptr;
};

SurfacePoint resolveSurfacePoint(const Scene& scene, uint32_t triangle, Vec2 bary);

}  // namespace psdr
