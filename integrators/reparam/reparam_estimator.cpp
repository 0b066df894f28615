#include <psdr/integrators/reparam/reparam_estimator.h>

#include <algorithm>
#include <cmath>

#include <psdr/core/error.h>
#include <psdr/geometry/film_projection.h>
#include <psdr/geometry/mesh_edges.h>
#include <psdr/integrators/reparam/occluder_selection.h>
#include <psdr/integrators/reparam/von_mises_fisher.h>

namespace psdr {
namespace {

using ad::Real;
using V3 = ad::Vec3<Real>;

// Keeps the auxiliary rays' random numbers apart from the camera and light streams.
constexpr uint64_t kPurposeReparam = 0x5245504152414dull;
constexpr int kMaxAuxiliaryRays = 16;

V3 constant(const Vec3& v) { return V3(v); }

// The point where the ray (o, d) meets the plane of a triangle, on the tape: it slides over the
// surface as the ray turns and as the triangle moves (not a material point).
struct RayPoint {
    V3 position, normal;
    ad::Vec2<Real> bary;  // (b1, b2), extended beyond the triangle
};

// With `fixed`, the triangle is taken at θ0: the point then moves only with the ray.
RayPoint intersectOnTape(const DifferentiableGeometry& geometry, uint32_t triangle, const V3& o, const V3& d,
                         bool fixed = false) {
    auto v = geometry.triangle<Real>(triangle);
    if (fixed)
        for (V3& corner : v) corner = detach(corner);
    const ad::TriangleHit<Real> h = intersect_triangle(o, d, v[0], v[1], v[2]);
    return {o + d * h.t, normalize(cross(v[1] - v[0], v[2] - v[0])), {h.b1, h.b2}};
}

// Eq. 19: R(θ0) = I and ∂R ω_P0 = ∂ω_P, with ω_P the unit direction from `origin` to the selected
// point (Appendix B's rotation from its detached value to itself).
Rotation<Real> following(const V3& origin, const V3& point) {
    const V3 omega = normalize(point - origin);
    return rotationBetween(detach(omega), omega);
}

// Point i of n in [0, 1)²: in cell i of a strata × strata grid, uniform once the grid is full.
Vec2 stratified(int i, int strata, Rng& rng) {
    const Vec2 u(rng.next(), rng.next());
    return i < strata * strata ? (Vec2(float(i % strata), float(i / strata)) + u) / float(strata) : u;
}

Rotation<Real> identity() { return rotationBetween(V3(Vec3(0, 0, 1)), V3(Vec3(0, 0, 1))); }

AuxiliaryHit auxiliaryHit(const Scene& scene, uint32_t triangle, Vec2 bary) {
    const SurfacePoint p = resolveSurfacePoint(scene, triangle, bary);
    return {triangle, bary, p.position, p.geometricNormal, scene.locate(triangle).shape};
}

}  // namespace

ReparamEstimator::ReparamEstimator(const DifferentiableScene& scene, const RenderOptions& pass,
                                   const ReparamOptions& reparam)
    : scene_(scene),
      camera_(scene.scene().cameras.at(size_t(pass.camera))),
      ctx_{scene.scene(), scene.geometry(), scene.parameters(), camera_},
      pass_(pass),
      reparam_(reparam),
      borderPaths_{scene.scene(), scene.tracer(), scene.lights(), nullptr, pass.restir} {
    if (reparam.auxiliaryRays < 1 || reparam.auxiliaryRays > kMaxAuxiliaryRays)
        fail("", "--reparam-rays", "must be between 1 and " + std::to_string(kMaxAuxiliaryRays));
    if (!(reparam.kappa > 0.0f) || !std::isfinite(reparam.kappa))
        fail("", "--reparam-kappa", "must be a positive finite number, not " + std::to_string(reparam.kappa));
    const Scene& s = scene.scene();
    emitterArea_.resize(s.shapes.size());
    bounds_.resize(s.shapes.size());
    std::vector<uint32_t> emitters;
    for (uint32_t i = 0; i < s.shapes.size(); ++i) {
        if (s.shapes[i].emitter < 0) continue;
        emitters.push_back(i);
        const TriangleMesh& mesh = s.shapes[i].mesh;
        std::vector<float> areas(mesh.triangles.size());
        for (size_t t = 0; t < areas.size(); ++t)
            areas[t] =
                glm::length(glm::cross(mesh.vertex(t, 1) - mesh.vertex(t, 0), mesh.vertex(t, 2) - mesh.vertex(t, 0)));
        emitterArea_[i] = Distribution1D(areas);
        Vec3 lo(INFINITY), hi(-INFINITY);
        for (const Vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
        bounds_[i] = {0.5f * (lo + hi), 0.5f * glm::length(hi - lo)};
    }
    std::vector<float> lengths;
    outlineOfShape_.assign(s.shapes.size(), 0.0);
    for (const MeshEdge& e : buildEdges(s, emitters)) {
        // A smooth emitter's outline is no discontinuity (§6): it has no flux term.
        if (!e.isBoundary() || s.emitters[size_t(s.shapes[e.shape].emitter)].smooth()) continue;
        const TriangleMesh& mesh = s.shapes[e.shape].mesh;
        const Vec3 a = mesh.positions[e.v0], b = mesh.positions[e.v1], c = mesh.positions[e.opposite0];
        const Vec3 n = glm::cross(mesh.vertex(e.face0, 1) - mesh.vertex(e.face0, 0),
                                  mesh.vertex(e.face0, 2) - mesh.vertex(e.face0, 0));
        Vec3 outward = glm::normalize(glm::cross(b - a, n));
        if (glm::dot(outward, c - a) > 0.0f) outward = -outward;
        outline_.push_back({e.shape, e.v0, e.v1, e.face0, outward});
        lengths.push_back(glm::length(b - a));
        outlineOfShape_[e.shape] += double(lengths.back());
    }
    outlineLength_ = Distribution1D(lengths);
    outlineTotal_ = outlineLength_.total();
}

Rotation<Real> ReparamEstimator::pixelRotation(int x, int y, Rng& rng) const {
    // Auxiliary film points stratified over the footprint square around the pixel centre.
    const int n = reparam_.auxiliaryRays, strata = int(std::sqrt(float(n)));
    const float side = reparam_.pixelFootprint;
    AuxiliaryHit hits[kMaxAuxiliaryRays];
    int count = 0;
    for (int i = 0; i < n; ++i) {
        const Vec2 u = stratified(i, strata, rng);
        const Vec2 film = Vec2(float(x) + 0.5f, float(y) + 0.5f) + (u - 0.5f) * side;
        const std::optional<Hit> hit = scene_.tracer().intersect(Ray{camera_.eye(), camera_.direction(film.x, film.y)});
        if (hit) hits[count++] = auxiliaryHit(scene_.scene(), hit->triangle, hit->bary);
    }
    rays_.fetch_add(uint64_t(n), std::memory_order_relaxed);
    const int chosen = selectOccluder(camera_.eye(), std::span(hits, size_t(count)));
    if (chosen < 0) return identity();
    return following(constant(camera_.eye()),
                     scene_.geometry().position<Real>(hits[chosen].triangle, hits[chosen].bary));
}

ad::Vec3<Real> ReparamEstimator::pixelBorderFlux(int x, int y, const Rotation<Real>& pixel, Rng& rng) const {
    // −∮ L (v_R·n) dl over the pixel border (length 4). Paired: two points at the same parameter on
    // opposite sides (weight 2 each), whose fluxes of a near-uniform film motion cancel where L is
    // the same at both; unpaired: one point on one of the four sides.
    const bool paired = reparam_.pairedBorders;
    const int side0 = std::min(int(rng.next() * 4.0f), 3);
    const float t = rng.next();
    const Method strategy = pass_.method == Method::PT ? Method::PT : Method::RIS;
    V3 flux(Vec3(0.0f));
    for (int i = 0; i < (paired ? 2 : 1); ++i) {
        const int side = (side0 + 2 * i) % 4;  // 0 top, 1 right, 2 bottom, 3 left
        const Vec2 offset = side == 0 ? Vec2(t, 0) : side == 1 ? Vec2(1, t) : side == 2 ? Vec2(t, 1) : Vec2(0, t);
        const Vec2 normal = side == 0 ? Vec2(0, -1) : side == 1 ? Vec2(1, 0) : side == 2 ? Vec2(0, 1) : Vec2(-1, 0);
        const Vec2 film = Vec2(float(x), float(y)) + offset;
        PassStatistics count;
        const Color L = borderPaths_.sample(camera_, film, strategy, pass_.ris, rng, count).radiance();
        rays_.fetch_add(count.rays, std::memory_order_relaxed);
        if (L == Color(0.0f) || !isFinite(L)) continue;
        // v_R·n: the film motion of the rotated border ray along n.
        const ad::Vec2<Real> moved =
            projectToFilm(camera_, constant(camera_.eye()) + pixel(constant(camera_.direction(film.x, film.y))));
        const Real motion = moved.x * normal.x + moved.y * normal.y;
        flux += constant(L) * ((motion - value(motion)) * (paired ? -2.0f : -4.0f));
    }
    return flux;
}

bool ReparamEstimator::convolved(const Shading& x1, uint32_t shape) const {
    const auto& [centre, radius] = bounds_[shape];
    const float distance = glm::length(centre - x1.point.position);
    const float angularRadius = distance > radius ? std::asin(radius / distance) : kPi;
    return angularRadius > reparam_.convolutionAngle;
}

ReparamEstimator::EmitterFrame ReparamEstimator::emitterFrame(const Shading& x1, uint32_t shape, Rng& rng) const {
    // Auxiliary rays towards points of the emitter (the support of its integral), stratified by
    // area. A ray that reaches its point contributes the emitter point itself.
    const Scene& s = scene_.scene();
    const int n = reparam_.auxiliaryRays;
    AuxiliaryHit hits[kMaxAuxiliaryRays];
    int reached = 0;
    for (int i = 0; i < n; ++i) {
        float remapped = 0.0f;
        const uint32_t local = uint32_t(emitterArea_[shape].sample((float(i) + rng.next()) / float(n), &remapped));
        const Vec2 bary = uniformTriangleBarycentrics(remapped, rng.next());
        const uint32_t triangle = s.globalTriangle(shape, local);
        const std::optional<Hit> hit =
            scene_.tracer().intersect(scene_.tracer().segment(x1.origin, s.shapes[shape].mesh.point(local, bary)));
        hits[i] = hit ? auxiliaryHit(s, hit->triangle, hit->bary) : auxiliaryHit(s, triangle, bary);
        reached += !hit;
    }
    rays_.fetch_add(uint64_t(n), std::memory_order_relaxed);
    const AuxiliaryHit& chosen = hits[selectOccluder(x1.origin, std::span(hits, size_t(n)))];
    return {following(x1.position, scene_.geometry().position<Real>(chosen.triangle, chosen.bary)),
            float(reached) / float(n), std::nullopt};
}

ReparamEstimator::EmitterFrame ReparamEstimator::kernelFrame(const Shading& x1, uint32_t shape, const Vec3& mean,
                                                             Rng& rng) const {
    // The auxiliary rays follow k(ω, ·), the support of the inner integral around the mean ω.
    const float kappa = reparam_.kappa;
    const int n = reparam_.auxiliaryRays, strata = int(std::sqrt(float(n)));
    AuxiliaryHit hits[kMaxAuxiliaryRays];
    int count = 0, reached = 0;
    for (int i = 0; i < n; ++i) {
        const std::optional<Hit> hit =
            scene_.tracer().intersect(Ray{x1.origin, sampleVonMisesFisher(mean, kappa, stratified(i, strata, rng))});
        if (!hit) continue;
        hits[count++] = auxiliaryHit(scene_.scene(), hit->triangle, hit->bary);
        reached += hits[count - 1].object == shape;
    }
    rays_.fetch_add(uint64_t(n), std::memory_order_relaxed);
    const int chosen = selectOccluder(x1.origin, std::span(hits, size_t(count)));
    const Rotation<Real> rotation =
        chosen < 0 ? identity()
                   : following(x1.position, scene_.geometry().position<Real>(hits[chosen].triangle, hits[chosen].bary));
    return {rotation, float(reached) / float(n), mean};
}

ReparamEstimator::EmitterFrames ReparamEstimator::kernelFrames(const Shading& x1, uint32_t shape, const Vec3& wi,
                                                               Rng& rng) const {
    // Eq. 16-18 with the two samples drawn in the other order: the integration direction ν = ω_i is
    // the pipeline's sample (density p), and the kernel's mean ω ~ k(ν, ·) (k is symmetric). The
    // pair has density p(ν) k(ν, ω), which covers the emitter in ν and the whole sphere in ω, so no
    // support is lost and Appendix D's C(μ) is 1 here (it corrects an outer sample confined to the
    // hemisphere, which ours is not); and the primal f(ν)/p(ν) is the pipeline's own.
    EmitterFrames frames;
    const Vec3 mean = sampleVonMisesFisher(wi, reparam_.kappa, Vec2(rng.next(), rng.next()));
    frames.frame[0] = kernelFrame(x1, shape, mean, rng);
    if (reparam_.antitheticKernels) {
        // §5.4 in our order: the partner shares ν (and its shadow ray) and differs only in the
        // reparameterisation's random numbers. Its mean is ω turned by π about ν, which has the same
        // density k(ν, ·) (k depends on ν·ω only), so each half is unbiased. The kernel weight's
        // derivative κ Ω·(ν × ω) changes sign with ν × ω, so the pair's cancel to first order where
        // the two rotations have the same angular velocity Ω.
        frames.frame[1] = kernelFrame(x1, shape, glm::normalize(2.0f * glm::dot(wi, mean) * wi - mean), rng);
        frames.count = 2;
    }
    return frames;
}

ReparamEstimator::EmitterFrames ReparamEstimator::framesFor(const Shading& x1, uint32_t shape, const Vec3& wi,
                                                            Rng& rng) const {
    return convolved(x1, shape) ? kernelFrames(x1, shape, wi, rng) : EmitterFrames{{emitterFrame(x1, shape, rng)}};
}

ad::Vec3<Real> ReparamEstimator::emitterIntegrand(const Shading& x1, const EmitterFrame& frame, const Vec3& wi,
                                                  uint32_t triangle, float weight, bool fixedScene) const {
    // Eq. 15 for the emitter integral in solid angle at x1(θ): ω_i fixed, R ω_i met with the
    // emitter triangle; `weight` = 1/p(ω_i) at θ0 (detached). Visibility is constant. Convolved,
    // Eq. 18: times k(R ω_i, ω) / p_k, with p_k = k(ω_i, ω) the kernel at θ0 (detached).
    // `fixedScene`: the scene at θ0, so that the integrand moves with R only.
    const Scene& scene = scene_.scene();
    const TriangleRef ref = scene.locate(triangle);
    const V3 w = frame.rotation(constant(wi));
    const V3 origin = fixedScene ? detach(x1.position) : x1.position,
             normal = fixedScene ? detach(x1.normal) : x1.normal;
    const RayPoint x0 = intersectOnTape(scene_.geometry(), triangle, origin, w, fixedScene);
    const Real cos0 = -dot(x0.normal, w), cos1 = abs(dot(normal, w));
    const AreaEmitter& e = scene.emitters[size_t(scene.shapes[ref.shape].emitter)];
    // The point slides over the emitter, so its uv is on the tape; only a smooth emitter reads it.
    const ad::Vec2<Real> uv = e.smooth() ? scene.shapes[ref.shape].mesh.uv(ref.local, x0.bary) : x0.bary;
    Real kernel(1.0f);
    if (frame.kernel) {
        const Real k = vmfPdf<Real>(constant(*frame.kernel), w, reparam_.kappa);
        kernel = k / value(k);  // R = I at θ0, so value(k) = k(ω_i, ω)
    }
    const V3 radiance = ctx_.radiance<Real>(int(ref.shape));
    return unshadowedContribution(fixedScene ? detach(radiance) : radiance, fixedScene ? detach(x1.albedo) : x1.albedo,
                                  e.eval(cos0, uv.x, uv.y), cos1, Real(weight), kernel);
}

ad::Vec3<Real> ReparamEstimator::lightSampleIntegrand(const Shading& x1, const EmitterFrame& frame, const Vec3& wi,
                                                      uint32_t triangle, float weight) const {
    const V3 f = emitterIntegrand(x1, frame, wi, triangle, weight);
    if (!frame.kernel || !reparam_.mirroredDirections) return f;
    // §5.4's pair with a shared kernel (Eq. 27-28 share ω and R_ω, not the direction): the partner
    // of the lit light sample ν is ν' = ν turned by π about the kernel's mean ω. It makes the same
    // angle with ω, so k(ν', ω) = k(ν, ω), and the map (ν, ω) ↦ (ν', ω) keeps measure: (ν', ω) has
    // density p(ν) k(ν', ω), and f(R_ω ν') k(R_ω ν', ω) / (p(ν) k(ν', ω)) is unbiased wherever ν'
    // can be reached this way, i.e. where ν' is lit. Both samples cover a lit direction x there
    // (weights ½, ½) and only the light sample where x's mirror is not lit (weight 1, the
    // partner's weight 0): the weights sum to 1 at every lit x, and are fixed at θ0, so they add
    // no border that moves with R. With R shared, the kernel weights' derivatives κ ω·∂(R ν) and
    // κ ω·∂(R ν') have opposite signs (ν' − ω ≈ ω − ν) and cancel where both are lit; where ν' is
    // shadowed, the light sample keeps its full weight, which carries the shadow's derivative.
    const Vec3 mirrored = glm::normalize(2.0f * glm::dot(*frame.kernel, wi) * *frame.kernel - wi);
    rays_.fetch_add(1, std::memory_order_relaxed);
    const std::optional<Hit> hit = scene_.tracer().intersect(Ray{x1.origin, mirrored});
    if (!hit) return f;
    const SurfacePoint y = resolveSurfacePoint(scene_.scene(), hit->triangle, hit->bary);
    if (!y.emitter || y.emitter->emitted(-glm::dot(y.geometricNormal, mirrored), y.uv) == Color(0.0f)) return f;
    const V3 partner = emitterIntegrand(x1, frame, mirrored, hit->triangle, weight);
    if (value(partner.x) == 0.0f && value(partner.y) == 0.0f && value(partner.z) == 0.0f) return f;
    return (f + partner) * 0.5f;
}

ad::Vec3<Real> ReparamEstimator::outlineFlux(const Shading& x1, const std::optional<EmitterFrames>& light,
                                             uint32_t lightShape, Rng& rng) const {
    if (outline_.empty()) return V3(Vec3(0.0f));
    // A point uniform by length on the emitters' outlines: −∮ f_A V (v·n) dl, v the motion of the
    // rotated ray's point on the emitter relative to the emitter's own border.
    float u = 0.0f;
    const OutlineEdge& e = outline_[outlineLength_.sample(rng.next(), &u)];
    const Scene& s = scene_.scene();
    const TriangleMesh& mesh = s.shapes[e.shape].mesh;
    const Vec3 a = mesh.positions[e.v0], b = mesh.positions[e.v1], xb = a + (b - a) * u;
    const Vec3 normal = glm::normalize(
        glm::cross(mesh.vertex(e.face, 1) - mesh.vertex(e.face, 0), mesh.vertex(e.face, 2) - mesh.vertex(e.face, 0)));
    const AreaEmitter* emitter = &s.emitters[size_t(s.shapes[e.shape].emitter)];
    const LightContribution c = unshadowedContribution(
        x1.point, x1.wo, LightVertex{false, xb, Vec3(0.0f), normal, emitter}, scene_.tracer(), s);
    bool visible = false;
    if (c.value != Color(0.0f)) {
        rays_.fetch_add(1, std::memory_order_relaxed);
        visible = !scene_.tracer().occluded(c.shadowRay);
    }
    const Vec3 towardsOutline = glm::normalize(xb - x1.point.position);
    const bool shared = light && lightShape == e.shape && !light->convolved();
    const EmitterFrames frames = shared ? *light : framesFor(x1, e.shape, towardsOutline, rng);
    // Eq. 25-26 with α = the frame's visible fraction (it depends on the auxiliary rays only): a
    // rotation keeps solid angle, so for the unshadowed integrand f of the scene at θ0, turned by
    // R(θ), the flux ∮ f v_R·n and ∫ ∂f(Rω) dω over the emitter cancel in expectation given R;
    // when only R moves things, a fully lit emitter's flux terms cancel exactly. A convolved
    // integral gets none: every sample has its own rotation R_ω, so the control variate's samples
    // would not share the light sample's and would only add their own variance (docs/reparam.md).
    const float alpha = reparam_.controlVariates && !frames.convolved() ? frames.frame[0].visible : 0.0f;
    V3 out(Vec3(0.0f));
    if (c.value != Color(0.0f) && (visible || alpha > 0.0f)) {
        // The rotated ray's point q against the outline's point m: with the scene on the tape for
        // the estimate, at θ0 for the control variate (which must move with R only, or it would
        // subtract α times the unshadowed derivative of a moving light or shading point). Convolved,
        // the flux is averaged over the kernel frames.
        const DifferentiableGeometry& g = scene_.geometry();
        const uint32_t face = s.globalTriangle(e.shape, e.face);
        const V3 va = g.vertex<Real>(e.shape, e.v0), vb = g.vertex<Real>(e.shape, e.v1);
        for (const EmitterFrame& frame : frames.all()) {
            const V3 ray = frame.rotation(constant(towardsOutline));
            const Real motion = dot(constant(e.outward),
                                    intersectOnTape(g, face, x1.position, ray).position - (va + (vb - va) * Real(u)));
            const Real motionR = dot(constant(e.outward),
                                     intersectOnTape(g, face, detach(x1.position), ray, true).position - constant(xb));
            out += constant(c.value) *
                   (((motion - value(motion)) * (visible ? 1.0f : 0.0f) - (motionR - value(motionR)) * alpha) *
                    float(-outlineTotal_ / frames.count));
        }
    }
    if (alpha > 0.0f) {
        // The unshadowed ∫ ∂f(Rω) dω over this emitter, one point uniform by area, divided by the
        // probability (its outline's share of the length) of having picked this emitter.
        float remapped = 0.0f;
        const uint32_t local = uint32_t(emitterArea_[e.shape].sample(rng.next(), &remapped));
        const Vec2 bary = uniformTriangleBarycentrics(remapped, rng.next());
        const Vec3 toLight = mesh.point(local, bary) - x1.point.position;
        const float r2 = glm::dot(toLight, toLight);
        const Vec3 wi = toLight / std::sqrt(r2);
        const SurfacePoint y = resolveSurfacePoint(s, s.globalTriangle(e.shape, local), bary);
        const LightContribution cv = unshadowedContribution(
            x1.point, x1.wo, LightVertex{false, y.position, Vec3(0.0f), y.geometricNormal, emitter}, scene_.tracer(),
            s);
        if (cv.value != Color(0.0f)) {
            const float weight = float(emitterArea_[e.shape].total() * 0.5 * outlineTotal_ / outlineOfShape_[e.shape]) *
                                 -glm::dot(y.geometricNormal, wi) / r2;
            const V3 f = emitterIntegrand(x1, frames.frame[0], wi, s.globalTriangle(e.shape, local), weight, true);
            out += (f - detach(f)) * -alpha;
        }
    }
    return out;
}

ad::Vec3<Real> ReparamEstimator::record(const CameraSample& sample) const {
    const auto& [x, y, s, path] = sample;
    const Scene& scene = scene_.scene();
    const uint64_t pixel = pixelKey(pass_.camera, uint64_t(y) * uint64_t(camera_.width()) + uint64_t(x));
    Rng rng(pass_.seed, kPurposeReparam, pass_.frame, pixel, uint64_t(s));
    const Rotation<Real> pixelR = pixelRotation(x, y, rng);
    V3 out = pixelBorderFlux(x, y, pixelR, rng);
    if (path.hit) {
        // Eq. 15 for the pixel integral: the camera ray turned by R, met with the surface it hit at
        // θ0; film area per solid angle ∝ (f·ω)⁻³, so ω ↦ Rω has the film Jacobian (f·ω / f·Rω)³.
        const V3 d = pixelR(constant(path.direction));
        const RayPoint x1 = intersectOnTape(scene_.geometry(), path.triangle, constant(camera_.eye()), d);
        const Real ratio = glm::dot(camera_.forward(), path.direction) / dot(constant(camera_.forward()), d);
        const Real jacobian = ratio * ratio * ratio;
        const TriangleRef ref1 = scene.locate(path.triangle);
        const Shape& shape1 = scene.shapes[ref1.shape];
        V3 f(Vec3(0.0f));
        if (shape1.emitter >= 0) {
            const AreaEmitter& e = scene.emitters[size_t(shape1.emitter)];
            const Real cosE = -dot(x1.normal, d);
            if (value(cosE) > 0.0f) {
                const ad::Vec2<Real> uv = e.smooth() ? shape1.mesh.uv(ref1.local, x1.bary) : x1.bary;  // read if smooth
                f += e.emitted(ctx_.radiance<Real>(int(ref1.shape)), cosE, uv.x, uv.y);
            }
        }
        if (shape1.material >= 0) {
            const SurfacePoint p = resolveSurfacePoint(scene, path.triangle, path.bary);
            const Vec3 wo = -path.direction;
            const Vec3 origin = p.position + std::copysign(scene_.tracer().epsilon(), glm::dot(p.geometricNormal, wo)) *
                                                 p.geometricNormal;
            const Shading x{
                p,
                wo,
                origin,
                x1.position,
                shape1.mesh.useVertexNormals ? constant(p.shadingNormal) : x1.normal,  // fixed (docs/gradients.md)
                ctx_.albedo<Real>(scene.materials[size_t(shape1.material)], shape1.material,
                                  shape1.mesh.uv(ref1.local, x1.bary))};
            std::optional<EmitterFrames> light;
            uint32_t lightShape = 0;
            if (path.lit && path.y.isEnvironment()) {
                // Environment light: the direction is not reparameterised (its occluders are missed).
                const Vec3 w = scene.envmap->uvToDirection(path.y.coords);
                f += unshadowedContribution(constant(scene.envmap->eval(w)), x.albedo, Real(1.0f),
                                            abs(dot(x.normal, constant(w))), Real(path.weight));
            } else if (path.lit) {
                const LightVertex vertex = scene_.lights().resolve(path.y);
                const Vec3 toLight = vertex.position - p.position;
                const float r2 = glm::dot(toLight, toLight);
                const Vec3 wi = toLight / std::sqrt(r2);
                lightShape = scene.locate(path.y.triangle).shape;
                light = framesFor(x, lightShape, wi, rng);
                // 1/p(ω_i) = weight · cos θ0 / r² (the path's weight is per unit area).
                const float weight = path.weight * -glm::dot(vertex.normal, wi) / r2 / float(light->count);
                for (const EmitterFrame& frame : light->all())
                    f += lightSampleIntegrand(x, frame, wi, path.y.triangle, weight);
            }
            out += outlineFlux(x, light, lightShape, rng);
        }
        out += f * jacobian;
    }
    return out;
}

}  // namespace psdr
