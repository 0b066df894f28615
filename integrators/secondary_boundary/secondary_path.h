// Steps S.2-S.3 of multi-directional sampling (paper §5.2) and F_bnd of Eq. 22 without ∂L/∂I:
// given an edge point x_B and a light vertex x0 that sees it, trace from x_B away from x0 to the
// receiver x1, connect x1 to the camera centre, and evaluate
//   f(x0, x1, x2) · J^B = L_e · f_s · G(x0↔x1) · W_e G(x1↔x2) · J^B
// (camera importance of docs/derivations.md §1), with the boundary normal n_∂ on the emitter
// pointing to the side that the edge's faces shadow from x1 (f jumps from f to 0 across it).
#pragma once
#include <psdr/core/light_sampler.h>
#include <psdr/geometry/mesh_edges.h>
#include <psdr/geometry/ray_tracer.h>
#include <psdr/integrators/forward/direct_lighting.h>

namespace psdr {

struct SecondaryPath {
    bool reachedReceiver = false;  // x1 was found (kept in edge reservoirs for Algorithm 8)
    uint32_t receiverTriangle = 0;
    Vec2 receiverBary{0.0f};
    bool valid = false;  // a boundary path with a pixel and a non-zero value
    int pixel = -1;      // y·W + x
    Color value{0.0f};   // f · J^B
    Vec3 normal{0.0f};   // n_∂: unit, tangent to the emitter, towards the shadowed side
    uint32_t emitterTriangle = 0;
};

// x_B = edge point on `edge` (at position xB); y = the light vertex. Counts the rays it traces.
SecondaryPath connectSecondaryPath(const Scene& scene, const RayTracer& tracer, const Camera& camera,
                                   const MeshEdge& edge, const Vec3& xB, const LightSample& y, const LightVertex& light,
                                   PassStatistics& count);

}  // namespace psdr
