// The material-form contribution f̂(p̄) of a sampled path (paper Eq. 8, note §2), written once on
// the scalar type T: float reproduces the forward estimate, ad::Real records it on the tape.
//   f̂ = L_e(x0→x1) · f_s · G(x0↔x1) · [W_e G(x1↔x2) / p(x1)] · A0(θ)/A0(θ0) · A1(θ)/A1(θ0)
// with material points fixed, visibility constant (its jumps are the boundary terms), and the
// camera factor divided by its detached value (1 at θ0; its derivative is the film-space motion).
#pragma once
#include "core/light_sampler.h"
#include "core/surface_point.h"
#include "geometry/differentiable_geometry.h"
#include "integrators/forward/path_sample.h"

namespace psdr {

// Everything the contribution reads: current geometry, the parameter bindings of materials and
// emitters, and the camera.
struct ContributionContext {
    const Scene& scene;
    const DifferentiableGeometry& geometry;
    const ParameterSet& parameters;
    const Camera& camera;

    template <class T>
    ad::Vec3<T> albedo(const DiffuseMaterial& material, int materialIndex, psdr::Vec2 uv) const {
        using namespace psdr::ad;
        const ad::ParamIndex base = parameters.base(ParameterKind::Albedo, materialIndex);
        const Texture& texture = material.albedo;
        if (texture.isConstant()) {
            const float* c = &texture.constant().x;
            return ad::Vec3<T>(ad::param<T>(c[0], base), ad::param<T>(c[1], base == ad::kNoParam ? ad::kNoParam : base + 1),
                               ad::param<T>(c[2], base == ad::kNoParam ? ad::kNoParam : base + 2));
        }
        const Image& image = *texture.image();
        const ad::TextureRef ref{reinterpret_cast<const float*>(image.pixels().data()), image.width(), image.height(), base};
        return bilinear(ref, ad::Vec2<T>(T(uv.x), T(uv.y)));
    }

    template <class T>
    ad::Vec3<T> radiance(int shape) const {
        const ad::ParamIndex base = parameters.base(ParameterKind::Radiance, shape);
        const float* L = &scene.emitters[size_t(scene.shapes[size_t(shape)].emitter)].radiance.x;
        return ad::Vec3<T>(ad::param<T>(L[0], base), ad::param<T>(L[1], base == ad::kNoParam ? ad::kNoParam : base + 1),
                           ad::param<T>(L[2], base == ad::kNoParam ? ad::kNoParam : base + 2));
    }
};

// A material point resolved on the tape: position, unit geometric normal, area Jacobian.
template <class T>
struct MaterialPoint {
    ad::Vec3<T> position, normal;
    T areaJacobian;  // A(θ)/A(θ0), 1 at θ0

    MaterialPoint(const ContributionContext& ctx, uint32_t triangle, psdr::Vec2 bary) {
        using namespace psdr::ad;
        const auto v = ctx.geometry.triangle<T>(triangle);
        position = barycentric(v[0], v[1], v[2], bary.x, bary.y);  // fused: one node per component
        const ad::Vec3<T> areaNormal = area_normal(v[0], v[1], v[2]);
        const T twiceArea = length(areaNormal);
        normal = areaNormal / twiceArea;
        areaJacobian = twiceArea * (1.0f / value(twiceArea));
    }
};

// W_e·G(x1↔x2)/p(x1) of the note's §1 up to its constant (H/2t)²: |n1·(e − x1)| / (f·(x1 − e))³,
// divided by its own detached value.
template <class T>
T cameraFactor(const Camera& camera, const MaterialPoint<T>& x1) {
    using namespace psdr::ad;
    const ad::Vec3<T> toEye = ad::Vec3<T>(camera.eye()) - x1.position;
    const T depth = -dot(ad::Vec3<T>(camera.forward()), toEye);
    const T g = abs(dot(x1.normal, toEye)) / (depth * depth * depth);
    return g * (1.0f / value(g));
}

// The path's estimate of its pixel, f̂(p̄)/p(p̄) (RGB): emission of p1 seen by the camera plus, when
// the path is lit, the reflected light of y times its detached weight (1/p_c or r.W). With T = float
// it equals PathSample::radiance() of a hit path.
template <class T>
ad::Vec3<T> materialContribution(const ContributionContext& ctx, const PathSample& path) {
    using namespace psdr::ad;
    const Scene& scene = ctx.scene;
    const MaterialPoint<T> x1(ctx, path.triangle, path.bary);
    const T camera = cameraFactor(ctx.camera, x1);
    const TriangleRef ref1 = scene.locate(path.triangle);
    const Shape& shape1 = scene.shapes[ref1.shape];
    ad::Vec3<T> f(T(0.0f), T(0.0f), T(0.0f));

    if (shape1.emitter >= 0) {
        const AreaEmitter& e = scene.emitters[size_t(shape1.emitter)];
        const ad::Vec3<T> toEye = ad::Vec3<T>(ctx.camera.eye()) - x1.position;
        const T cosE = dot(x1.normal, toEye) / length(toEye);
        if (value(cosE) > 0.0f) {
            const T lobe = e.exponent == 0.0f ? T(1.0f) : pow(cosE, T(e.exponent));
            const psdr::Vec2 uv = shape1.mesh.uv(ref1.local, path.bary);  // fixed on a material point
            f += ctx.radiance<T>(int(ref1.shape)) * (lobe * e.falloff(uv.x, uv.y) * x1.areaJacobian * camera);
        }
    }
    if (!path.lit || shape1.material < 0) return f;

    const DiffuseMaterial& material = scene.materials[size_t(shape1.material)];
    const ad::Vec3<T> fs = ctx.albedo<T>(material, shape1.material, shape1.mesh.uv(ref1.local, path.bary)) * kInvPi;
    const bool shadingNormals = shape1.mesh.useVertexNormals;  // fixed in derivatives (docs/gradients.md)
    const ad::Vec3<T> n1 = shadingNormals ? ad::Vec3<T>(resolveSurfacePoint(scene, path.triangle, path.bary).shadingNormal)
                                          : x1.normal;
    if (path.y.isEnvironment()) {
        const psdr::Vec3 w = scene.envmap->uvToDirection(path.y.coords);
        const T cos1 = abs(dot(n1, ad::Vec3<T>(w)));
        return f + ad::Vec3<T>(scene.envmap->eval(w)) * fs * (cos1 * x1.areaJacobian * camera * path.weight);
    }
    const MaterialPoint<T> x0(ctx, path.y.triangle, path.y.coords);
    const ad::Vec3<T> d = x1.position - x0.position;
    const T r2 = dot(d, d);
    const ad::Vec3<T> w = d / sqrt(r2);
    const T cos0 = dot(x0.normal, w), cos1 = abs(dot(n1, w));
    const TriangleRef ref0 = scene.locate(path.y.triangle);
    const AreaEmitter& e = scene.emitters[size_t(scene.shapes[ref0.shape].emitter)];
    const T lobe = e.exponent == 0.0f ? T(1.0f) : pow(cos0, T(e.exponent));
    const psdr::Vec2 uv0 = scene.shapes[ref0.shape].mesh.uv(ref0.local, path.y.coords);
    const T scalar = lobe * e.falloff(uv0.x, uv0.y) * cos0 * cos1 / r2 * x0.areaJacobian * x1.areaJacobian * camera * path.weight;
    return f + ctx.radiance<T>(int(ref0.shape)) * fs * scalar;
}

}  // namespace psdr
