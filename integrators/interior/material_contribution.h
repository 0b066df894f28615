// The material-form contribution f̂(p̄) of a sampled path (paper Eq. 8, docs/derivations.md §2),
// written once on the scalar type T: float reproduces the forward estimate, ad::Real records it on
// the tape.
//   f̂ = L_e(x0→x1) · f_s · G(x0↔x1) · [W_e G(x1↔x2) / p(x1)] · A0(θ)/A0(θ0) · A1(θ)/A1(θ0)
// with material points fixed, visibility constant (its jumps are the boundary terms), and the
// camera factor divided by its detached value (1 at θ0; its derivative is the film-space motion).
#pragma once
#include <array>

#include <psdr/core/light_sampler.h>
#include <psdr/core/surface_point.h>
#include <psdr/geometry/differentiable_geometry.h>
#include <psdr/integrators/forward/direct_lighting.h>
#include <psdr/integrators/forward/path_sample.h>

namespace psdr {

// Everything the contribution reads: current geometry, the parameter bindings of materials and
// emitters, and the camera.
struct ContributionContext {
    const Scene& scene;
    const DifferentiableGeometry& geometry;
    const ParameterSet& parameters;
    const Camera& camera;

    // The albedo at uv, read through its parameter: fixed uv for a material point, uv on the tape
    // for a ray point that slides over the surface.
    template <class T>
    ad::Vec3<T> albedo(const DiffuseMaterial& material, int materialIndex, const ad::Vec2<T>& uv) const {
        using namespace psdr::ad;
        const ad::ParamIndex base = parameters.base(ParameterKind::Albedo, materialIndex);
        const Texture& texture = material.albedo;
        if (texture.isConstant()) return ad::param_vec3<T>(&texture.constant().x, base);
        const Image& image = *texture.image();
        const ad::TextureRef ref{reinterpret_cast<const float*>(image.pixels().data()), image.width(), image.height(),
                                 base};
        return bilinear(ref, uv);
    }

    template <class T>
    ad::Vec3<T> radiance(int shape) const {
        const ad::ParamIndex base = parameters.base(ParameterKind::Radiance, shape);
        return ad::param_vec3<T>(&scene.emitters[size_t(scene.shapes[size_t(shape)].emitter)].radiance.x, base);
    }
};

// A material point resolved on the tape: position and area normal (twice the triangle's area
// times its unit geometric normal), one fused node per component each.
template <class T>
struct MaterialPoint {
    ad::Vec3<T> position, areaNormal;

    MaterialPoint(const ContributionContext& ctx, uint32_t triangle, psdr::Vec2 bary)
        : MaterialPoint(ctx.geometry.triangle<T>(triangle), bary) {}
    MaterialPoint(const std::array<ad::Vec3<T>, 3>& v, psdr::Vec2 bary) {
        using namespace psdr::ad;
        position = barycentric(v[0], v[1], v[2], bary.x, bary.y);
        areaNormal = area_normal(v[0], v[1], v[2]);
    }
};

// The unit normal and area Jacobian A(θ)/A(θ0) (1 at θ0) of a material point: recorded only for
// the points that need them; the light point's reach the geometry term through its area normal.
template <class T>
struct MaterialFrame {
    ad::Vec3<T> normal;
    T areaJacobian;

    explicit MaterialFrame(const MaterialPoint<T>& x) {
        using namespace psdr::ad;
        const T twiceArea = length(x.areaNormal);
        normal = x.areaNormal / twiceArea;
        areaJacobian = twiceArea * (1.0f / value(twiceArea));
    }
};

// W_e·G(x1↔x2)/p(x1) of docs/derivations.md §1 up to its constant (H/2t)²:
// |n1·(e − x1)| / (f·(x1 − e))³, divided by its own detached value.
template <class T>
T cameraFactor(const Camera& camera, const ad::Vec3<T>& x1, const ad::Vec3<T>& n1) {
    using namespace psdr::ad;
    const T g = pinhole_term(x1, n1, camera.eye(), camera.forward());  // one fused node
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
    const MaterialFrame<T> frame1(x1);
    const T camera = cameraFactor(ctx.camera, x1.position, frame1.normal);
    const TriangleRef ref1 = scene.locate(path.triangle);
    const Shape& shape1 = scene.shapes[ref1.shape];
    ad::Vec3<T> f(T(0.0f), T(0.0f), T(0.0f));

    if (shape1.emitter >= 0) {
        const AreaEmitter& e = scene.emitters[size_t(shape1.emitter)];
        const ad::Vec3<T> toEye = ad::Vec3<T>(ctx.camera.eye()) - x1.position;
        const T cosE = dot(frame1.normal, toEye) / length(toEye);
        if (value(cosE) > 0.0f) {
            const psdr::Vec2 uv = shape1.mesh.uv(ref1.local, path.bary);  // fixed on a material point
            f += ctx.radiance<T>(int(ref1.shape)) * (e.eval(cosE, uv.x, uv.y) * frame1.areaJacobian * camera);
        }
    }
    if (!path.lit || shape1.material < 0) return f;

    const DiffuseMaterial& material = scene.materials[size_t(shape1.material)];
    const ad::Vec3<T> albedo = ctx.albedo<T>(material, shape1.material, shape1.mesh.uv(ref1.local, path.bary));
    const bool shadingNormals = shape1.mesh.useVertexNormals;  // fixed in derivatives (docs/gradients.md)
    const ad::Vec3<T> n1 = shadingNormals
                               ? ad::Vec3<T>(resolveSurfacePoint(scene, path.triangle, path.bary).shadingNormal)
                               : frame1.normal;
    if (path.y.isEnvironment()) {
        const psdr::Vec3 w = scene.envmap->uvToDirection(path.y.coords);
        const T cos1 = abs(dot(n1, ad::Vec3<T>(w)));
        return f + unshadowedContribution(ad::Vec3<T>(scene.envmap->eval(w)), albedo, T(1.0f), cos1,
                                          frame1.areaJacobian, camera, T(path.weight));
    }
    // cos0·cos1/r²·A0(θ)/A0(θ0) of the light point x0 in one fused node, straight from its
    // triangle's vertices (cos0 > 0 on lit paths: emitters are one-sided).
    const auto v0 = ctx.geometry.triangle<T>(path.y.triangle);
    const psdr::Vec2 b0 = path.y.coords;
    const T g = geometry_term(x1.position, n1, v0[0], v0[1], v0[2], b0.x, b0.y) *
                (1.0f / length(area_normal(value(v0[0]), value(v0[1]), value(v0[2]))));
    const TriangleRef ref0 = scene.locate(path.y.triangle);
    const AreaEmitter& e = scene.emitters[size_t(scene.shapes[ref0.shape].emitter)];
    // cos θ0 on the tape only where the lobe reads it: a Lambertian emitter records no light-point
    // frame (and cos θ0 > 0 on lit paths).
    T cos0(1.0f);
    if (!e.lambertian()) {
        const MaterialPoint<T> x0(v0, b0);
        const ad::Vec3<T> d = x1.position - x0.position;
        cos0 = dot(normalize(x0.areaNormal), d) / length(d);
    }
    const psdr::Vec2 uv0 = scene.shapes[ref0.shape].mesh.uv(ref0.local, path.y.coords);
    return f + unshadowedContribution(ctx.radiance<T>(int(ref0.shape)), albedo, e.eval(cos0, uv0.x, uv0.y), g,
                                      frame1.areaJacobian, camera, T(path.weight));
}

}  // namespace psdr
