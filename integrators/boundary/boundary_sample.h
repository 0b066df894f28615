// The one mechanism behind every boundary term (note §3): a sampled point on a moving film-space
// discontinuity, the radiance that appears or disappears across it, and its normal velocity
// relative to the material of the surface it lies on, n·(s_edge(θ) − s_bg(θ)), recorded on the tape
// from points that move with θ. d/dθ ∫ f = ∫ (f_A − f_B)(n·v) dℓ then becomes, per sample,
// Σ_j sign_j · ∂L/∂I[q_j] · radiance · d(motion)/dθ (Eq. 19-20 in film form).
#pragma once
#include <optional>
#include "geometry/differentiable_geometry.h"
#include "geometry/film_projection.h"
#include "integrators/interior/material_contribution.h"

namespace psdr {

struct BoundarySample {
    int pixels[2] = {-1, -1};     // pixel indices affected (y·W + x), −1 when absent
    float signs[2] = {1.0f, 1.0f};
    Color radiance{0.0f};         // f on the visible side, divided by (pdf · sample count)
    Vec2 normal{0.0f};            // unit film normal n of the discontinuity
    // The moving discontinuity: an edge point x_B = (1 − u)·v0 + u·v1 of a shape (primary
    // boundary), or none (pixel borders are fixed in film space).
    bool onEdge = false;
    uint32_t shape = 0, v0 = 0, v1 = 0;
    float u = 0.0f;
    // The surface the discontinuity lies on, as a material point (none: the environment).
    bool onSurface = false;
    uint32_t triangle = 0;
    Vec2 bary{0.0f};

    // n·(s_edge(θ) − s_bg(θ)) on T; its derivative is the normal velocity relative to the material.
    template <class T>
    T motion(const DifferentiableGeometry& geometry, const ContributionContext& ctx) const {
        using namespace psdr::ad;
        ad::Vec2<T> s(T(0.0f), T(0.0f));
        if (onEdge) {
            const ad::Vec3<T> a = geometry.vertex<T>(shape, v0), b = geometry.vertex<T>(shape, v1);
            s = projectToFilm(ctx.camera, a * (1.0f - u) + b * u);
        }
        if (onSurface) s = s - projectToFilm(ctx.camera, MaterialPoint<T>(ctx, triangle, bary).position);
        return s.x * normal.x + s.y * normal.y;
    }
};

}  // namespace psdr
