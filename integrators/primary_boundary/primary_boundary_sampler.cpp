#include <psdr/integrators/primary_boundary/primary_boundary_sampler.h>

#include <cmath>
#include <psdr/core/morton.h>

namespace psdr {

PrimaryBoundarySampler::PrimaryBoundarySampler(const PathSampler& paths, const PassContext& pass, const Camera& camera,
                                               const SilhouetteSampler& silhouettes, int sampleCount)
    : paths_(paths),
      pass_(pass),
      camera_(camera),
      silhouettes_(silhouettes),
      view_(cameraKey(pass.camera)),
      sampleCount_(sampleCount) {}

std::optional<SilhouetteSample> PrimaryBoundarySampler::silhouettePoint(uint32_t i) const {
    Rng rng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | i, 0);
    const float u0 = rng.next(), u1 = rng.next();
    return silhouettes_.sample(u0, u1);
}

uint32_t PrimaryBoundarySampler::orderKey(uint32_t i) const {
    const std::optional<SilhouetteSample> s = silhouettePoint(i);
    return s ? mortonCode(s->film) : 0;
}

std::optional<BoundarySample> PrimaryBoundarySampler::sample(uint32_t i, PassStatistics& count) const {
    const std::optional<SilhouetteSample> s = silhouettePoint(i);
    if (!s) return std::nullopt;
    const int px = int(std::floor(s->film.x)), py = int(std::floor(s->film.y));
    if (px < 0 || py < 0 || px >= camera_.width() || py >= camera_.height()) return std::nullopt;

    // The silhouette point must be the first thing the camera sees along its ray.
    const MeshEdge& e = silhouettes_.edge(s->edge);
    const TriangleMesh& mesh = paths_.scene.shapes[e.shape].mesh;
    const Vec3 xB = glm::mix(mesh.positions[e.v0], mesh.positions[e.v1], s->u);
    ++count.rays;
    if (paths_.tracer.occluded(paths_.tracer.segment(camera_.eye(), xB))) return std::nullopt;

    // The visible side: the background seen just past the silhouette (1e-3 pixel away).
    Rng lightRng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | i, 1);
    const Vec2 film = s->film - 1e-3f * s->occluderSide;
    const PathSample background = paths_.sample(camera_, film, pass_.method, pass_.ris, lightRng, count);
    const Color L = background.radiance();
    if (L == Color(0.0f) || !isFinite(L)) return std::nullopt;

    BoundarySample b;
    b.pixels[0] = py * camera_.width() + px;
    b.radiance = L / (s->pdf * float(sampleCount_));
    b.normal = s->occluderSide;
    b.onEdge = true;
    b.shape = e.shape;
    b.v0 = e.v0;
    b.v1 = e.v1;
    b.u = s->u;
    b.onSurface = background.hit;
    b.triangle = background.triangle;
    b.bary = background.bary;
    return b;
}

}  // namespace psdr
