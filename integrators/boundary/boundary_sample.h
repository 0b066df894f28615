// The one mechanism behind every boundary term (docs/derivations.md §3): a sampled point on a
// moving discontinuity, the radiance that appears or disappears across it, and its normal velocity
// relative to the material of the surface it lies on, recorded on the tape from points that move
// with θ. d/dθ ∫ f = ∫ (f_A − f_B)(n·v) dℓ then becomes, per sample,
// Σ_j sign_j · ∂L/∂I[q_j] · radiance · d(motion)/dθ. The primary and pixel boundaries (Eq. 19-20)
// move in the film: motion = n·(s_edge(θ) − s_bg(θ)); the secondary boundary (Eq. 25-26) lies on
// an emitter: motion = n_∂·p0(θ), p0(θ) the ray from the receiver point x1(θ) through the edge
// point x_B(θ) intersected with the moving emitter triangle and mapped to reference coordinates.
#pragma once
#include <optional>
#include <psdr/geometry/differentiable_geometry.h>
#include <psdr/geometry/film_projection.h>
#include <psdr/integrators/interior/material_contribution.h>

namespace psdr {

struct BoundarySample {
    int pixels[2] = {-1, -1};  // pixel indices affected (y·W + x), −1 when absent
    float signs[2] = {1.0f, 1.0f};
    Color radiance{0.0f};  // f on the visible side, divided by (pdf · sample count)
    Vec2 normal{0.0f};     // unit film normal n of the discontinuity
    // The moving discontinuity: an edge point x_B = (1 − u)·v0 + u·v1 of a shape (primary
    // boundary), or none (pixel borders are fixed in film space).
    bool onEdge = false;
    uint32_t shape = 0, v0 = 0, v1 = 0;
    float u = 0.0f;
    // The surface the discontinuity lies on, as a material point (none: the environment); for the
    // secondary boundary, the receiver x1 whose shadow boundary it is.
    bool onSurface = false;
    uint32_t triangle = 0;
    Vec2 bary{0.0f};
    // Secondary boundary: the emitter triangle the discontinuity lies on and n_∂ (3D, unit).
    bool onEmitter = false;
    uint32_t emitterTriangle = 0;
    Vec3 emitterNormal{0.0f};

    // The discontinuity's position along its normal on T; its derivative is the normal velocity
    // relative to the material.
    template <class T>
    T motion(const DifferentiableGeometry& geometry, const ContributionContext& ctx) const {
        using namespace psdr::ad;
        if (onEmitter) return emitterMotion<T>(geometry, ctx);
        ad::Vec2<T> s(T(0.0f), T(0.0f));
        if (onEdge) {
            const ad::Vec3<T> a = geometry.vertex<T>(shape, v0), b = geometry.vertex<T>(shape, v1);
            s = projectToFilm(ctx.camera, a * (1.0f - u) + b * u);
        }
        if (onSurface) s = s - projectToFilm(ctx.camera, MaterialPoint<T>(ctx, triangle, bary).position);
        return s.x * normal.x + s.y * normal.y;
    }

private:
    // n_∂·p0(θ) (Eq. 26): b(θ) = barycentrics of ray(x1(θ) → x_B(θ)) ∩ emitter(θ), and
    // p0(θ) = Σ b_i(θ)·v_i(θ0) with the reference (detached) emitter vertices.
    template <class T>
    T emitterMotion(const DifferentiableGeometry& geometry, const ContributionContext& ctx) const {
        using namespace psdr::ad;
        const ad::Vec3<T> x1 = MaterialPoint<T>(ctx, triangle, bary).position;
        const ad::Vec3<T> a = geometry.vertex<T>(shape, v0), b = geometry.vertex<T>(shape, v1);
        const ad::Vec3<T> xB = a * (1.0f - u) + b * u;
        const auto emitter = geometry.triangle<T>(emitterTriangle);
        const TriangleHit<T> hit = intersect_triangle(x1, xB - x1, emitter[0], emitter[1], emitter[2]);
        const auto reference = geometry.triangle<float>(emitterTriangle);
        const ad::Vec3<T> p0 = ad::Vec3<T>(reference[0]) * (1.0f - hit.b1 - hit.b2) +
                               ad::Vec3<T>(reference[1]) * hit.b1 + ad::Vec3<T>(reference[2]) * hit.b2;
        return dot(ad::Vec3<T>(emitterNormal), p0);
    }
};

// The boundary terms' estimator: a sample records motion(θ), the same in every channel; it reaches
// each of its pixels weighted by ±radiance (Eq. 20 / 26 once seeded with ∂L/∂I).
class BoundaryEstimator {
public:
    explicit BoundaryEstimator(const ContributionContext& ctx) : ctx_(ctx) {}

    ad::Vec3<ad::Real> record(const BoundarySample& b) const {
        const ad::Real motion = b.motion<ad::Real>(ctx_.geometry, ctx_);
        return {motion, motion, motion};
    }

private:
    ContributionContext ctx_;
};

}  // namespace psdr
