#include <psdr/integrators/secondary_boundary/secondary_boundary_sampler.h>

#include <algorithm>

#include <psdr/core/image.h>
#include <psdr/core/morton.h>
#include <psdr/core/resources.h>
#include <psdr/reservoir/spatiotemporal_reuse.h>

namespace psdr {

SecondaryBoundarySampler::SecondaryBoundarySampler(const PathSampler& paths, const PassContext& pass,
                                                   const Camera& camera, const ShadowEdgeSampler& edges,
                                                   const EdgeReservoirStore* previous, const Image* adjoint,
                                                   int sampleCount)
    : paths_(paths),
      pass_(pass),
      camera_(camera),
      edges_(edges),
      previous_(previous),
      adjoint_(adjoint),
      view_(cameraKey(pass.camera)),
      sampleCount_(sampleCount) {}

SecondaryBoundarySampler::Candidate SecondaryBoundarySampler::evaluate(const MeshEdge& edge, const Vec3& xB,
                                                                       const LightSample& y,
                                                                       PassStatistics& count) const {
    Candidate c;
    c.path = connectSecondaryPath(paths_.scene, paths_.tracer, camera_, edge, xB, y, paths_.lights.resolve(y), count);
    if (!c.path.valid) return c;
    // Eq. 24: p̂ = |F_bnd| = |∂L/∂I[q] · f · J^B| (without ∂L/∂I for derivative images).
    c.target =
        adjoint_ ? std::abs(glm::dot((*adjoint_)[size_t(c.path.pixel)], c.path.value)) : targetFunction(c.path.value);
    if (!std::isfinite(c.target)) c.target = 0.0f;
    return c;
}

Rng SecondaryBoundarySampler::stream(uint32_t i) const {
    return Rng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | kSecondaryBoundaryKey | i, 0);
}

std::optional<ShadowEdgePoint> SecondaryBoundarySampler::edgePoint(Rng& rng) const {
    const float e0 = rng.next(), e1 = rng.next();
    return edges_.sample(e0, e1);
}

uint32_t SecondaryBoundarySampler::orderKey(uint32_t i) const {
    Rng rng = stream(i);
    const std::optional<ShadowEdgePoint> point = edgePoint(rng);
    const Bounds& box = paths_.scene.bounds();
    return point ? mortonCode(point->position, box.lower, box.upper) : 0;
}

std::optional<BoundarySample> SecondaryBoundarySampler::sample(uint32_t i, PassStatistics& count,
                                                               EdgeReservoir* reservoir) const {
    Rng rng = stream(i);
    const std::optional<ShadowEdgePoint> point = edgePoint(rng);
    if (!point) return std::nullopt;
    const MeshEdge& edge = edges_.edge(point->edge);
    const LightSampler& lights = paths_.lights;

    // S.1: the light vertex and its detached weight 1/p(p0 | p^B).
    Candidate chosen;
    float weight = 0.0f;
    if (pass_.method == Method::PT) {
        const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
        const LightSample y = lights.sample(u0, u1, u2);
        const float pdf = lights.pdf(y);
        if (!(pdf > 0.0f)) return std::nullopt;
        chosen = evaluate(edge, point->position, y, count);
        weight = 1.0f / pdf;
    } else {
        Reservoir<LightSample> r;
        for (int m = 0; m < pass_.ris.candidates; ++m) {
            const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next(), uSelect = rng.next();
            const LightSample y = lights.sample(u0, u1, u2);
            const float pc = lights.pdf(y);
            const Candidate c = pc > 0.0f ? evaluate(edge, point->position, y, count) : Candidate{};
            if (r.update(y, pc > 0.0f ? c.target / pc : 0.0f, c.target, uSelect)) chosen = c;
        }
        r.finalize();
        const float meanWeight = r.M > 0.0f ? r.wSum / r.M : 0.0f;
        if (pass_.method == Method::ReSTIR && previous_) r = reuse(*point, r, rng, count, chosen);
        weight = r.W;
        if (reservoir) {
            *reservoir = EdgeReservoir{.valid = true,
                                       .shape = edge.shape,
                                       .v0 = edge.v0,
                                       .v1 = edge.v1,
                                       .u = point->u,
                                       .y = r.y,
                                       .W = r.W,
                                       .M = r.M,
                                       .meanWeight = meanWeight,
                                       .edgePdf = point->pdf,
                                       .reachedReceiver = chosen.path.reachedReceiver,
                                       .receiverTriangle = chosen.path.receiverTriangle,
                                       .receiverBary = chosen.path.receiverBary,
                                       .position = point->position};
        }
    }
    const SecondaryPath& path = chosen.path;
    if (!path.valid || !(weight > 0.0f)) return std::nullopt;

    BoundarySample b;
    b.pixels[0] = path.pixel;
    b.radiance = path.value * (weight / (point->pdf * float(sampleCount_)));
    if (!isFinite(b.radiance)) return std::nullopt;
    b.onEdge = true;
    b.shape = edge.shape;
    b.v0 = edge.v0;
    b.v1 = edge.v1;
    b.u = point->u;
    b.onSurface = true;
    b.triangle = path.receiverTriangle;
    b.bary = path.receiverBary;
    b.onEmitter = true;
    b.emitterTriangle = path.emitterTriangle;
    b.emitterNormal = path.normal;
    return b;
}

namespace {

bool sameSample(const LightSample& a, const LightSample& b) { return a.triangle == b.triangle && a.coords == b.coords; }

}  // namespace

Reservoir<LightSample> SecondaryBoundarySampler::reuse(const ShadowEdgePoint& point,
                                                       const Reservoir<LightSample>& current, Rng& rng,
                                                       PassStatistics& count, Candidate& chosen) const {
    constexpr int kMax = NeighbourSet::kMax;
    const NeighbourOptions& options = paths_.restir.neighbours;
    uint32_t slots[kMax];
    const Timer timer;
    const int n = previous_->neighbours(point.position, std::min(options.count, kMax),
                                        options.radius * paths_.scene.bounds().radius(), slots);
    count.reuseNanoseconds += uint64_t(timer.seconds() * 1e9);
    if (n == 0) return current;  // exactly streaming RIS

    // Input i's edge point: 0 is the current one, i > 0 the neighbours' (on the current geometry).
    ReuseCandidate<LightSample> inputs[kMax + 1];
    const MeshEdge* edges[kMax + 1];
    Vec3 positions[kMax + 1];
    inputs[0] = {current.y, current.W, current.M, current.targetY};
    edges[0] = &edges_.edge(point.edge);
    positions[0] = point.position;
    for (int i = 0; i < n; ++i) {
        const EdgeReservoir& r = (*previous_)[slots[i]];
        const std::optional<uint32_t> k = edges_.find(r.shape, r.v0, r.v1);
        inputs[i + 1] = {r.y, k ? r.W : 0.0f, r.M};
        edges[i + 1] = k ? &edges_.edge(*k) : nullptr;
        positions[i + 1] = r.position;
    }
    // p̂(y; p^B_i) = |F_bnd| at input i's edge point, visibility included (Eq. 24). The paths
    // evaluated at the current edge point are kept: the selected neighbour sample's is among them.
    LightSample evaluatedY[kMax + 1];
    Candidate evaluated[kMax + 1];
    int evaluatedCount = 0;
    auto target = [&](const LightSample& y, size_t i) {
        if (!edges[i]) return 0.0f;
        const Candidate c = evaluate(*edges[i], positions[i], y, count);
        if (i == 0 && evaluatedCount <= kMax) evaluatedY[evaluatedCount] = y, evaluated[evaluatedCount++] = c;
        return c.target;
    };
    float uniforms[kMax + 1];
    for (int i = 0; i <= n; ++i) uniforms[i] = rng.next();
    const Reservoir<LightSample> s = reuseReservoirs<LightSample>(
        paths_.restir.weights, std::span(inputs, size_t(n + 1)),
        paths_.restir.confidenceCap * float(pass_.ris.candidates), target, [&](size_t i) { return uniforms[i]; });
    if (s.W > 0.0f && !sameSample(s.y, current.y)) {
        const LightSample* found = std::find_if(evaluatedY, evaluatedY + evaluatedCount,
                                                [&](const LightSample& y) { return sameSample(y, s.y); });
        chosen = found != evaluatedY + evaluatedCount ? evaluated[found - evaluatedY]
                                                      : evaluate(edges_.edge(point.edge), point.position, s.y, count);
    }
    return s;
}

}  // namespace psdr
