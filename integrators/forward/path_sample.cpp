#include <psdr/integrators/forward/path_sample.h>

#include <mutex>

#include <psdr/core/error.h>
#include <psdr/core/parallel.h>
#include <psdr/core/progress.h>
#include <psdr/core/resources.h>
#include <psdr/core/surface_point.h>
#include <psdr/reservoir/spatiotemporal_reuse.h>

namespace psdr {

std::optional<ReuseWeights> parseReuseWeights(const std::string& name) {
    if (name == "auto") return ReuseWeights::Auto;
    if (name == "algorithm3") return ReuseWeights::Algorithm3;
    if (name == "pairwise") return ReuseWeights::Pairwise;
    return std::nullopt;
}

PathSample PathSampler::sample(const Camera& camera, Vec2 film, Method strategy, const RisOptions& ris, Rng& lightRng,
                               PassStatistics& count, const NeighbourSet* forced) const {
    PathSample path;
    path.film = film;
    path.direction = camera.direction(film.x, film.y);
    ++count.rays;
    const std::optional<Hit> hit = tracer.intersect(Ray{camera.eye(), path.direction});
    if (!hit) {
        if (scene.envmap) path.emitted = scene.envmap->eval(path.direction);
        return path;
    }
    path.hit = true;
    path.triangle = hit->triangle;
    path.bary = hit->bary;
    const SurfacePoint x1 = resolveSurfacePoint(scene, hit->triangle, hit->bary);
    const Vec3 wo = -path.direction;
    if (x1.emitter) path.emitted = x1.emitter->emitted(glm::dot(x1.geometricNormal, wo), x1.uv);
    if (!x1.material) return path;

    if (strategy == Method::PT) {
        const float u0 = lightRng.next(), u1 = lightRng.next(), u2 = lightRng.next();
        const LightSample y = lights.sample(u0, u1, u2);
        const float pdf = lights.pdf(y);
        if (!(pdf > 0.0f)) return path;
        const LightContribution c = unshadowedContribution(x1, wo, lights.resolve(y), tracer, scene);
        if (c.value == Color(0.0f)) return path;
        ++count.rays;
        if (tracer.occluded(c.shadowRay)) return path;
        path.lit = true;
        path.y = y;
        path.weight = 1.0f / pdf;
        path.reflected = c.value * path.weight;
        return path;
    }
    Color chosen;
    Reservoir<LightSample> r = streamingRIS(x1, wo, lights, tracer, scene, ris, lightRng, count, chosen);
    const float side = glm::dot(x1.geometricNormal, wo) >= 0.0f ? 1.0f : -1.0f;
    if (strategy == Method::ReSTIR && previous) {
        const Timer timer;
        const NeighbourSet neighbours = forced ? *forced : pickNeighbours(x1, side * x1.geometricNormal);
        count.reuseNanoseconds += uint64_t(timer.seconds() * 1e9);
        r = reuse(x1, wo, neighbours, r, ris, lightRng, count, chosen);
    }
    path.reservoir = StoredReservoir{.valid = true,
                                     .triangle = hit->triangle,
                                     .bary = hit->bary,
                                     .side = side,
                                     .y = r.y,
                                     .W = r.W,
                                     .M = r.M,
                                     .position = x1.position,
                                     .normal = side * x1.geometricNormal,
                                     .domainPosition = x1.position,
                                     .domainNormal = x1.geometricNormal};
    if (r.W > 0.0f && chosen != Color(0.0f)) {
        path.lit = true;
        path.y = r.y;
        path.weight = r.W;
        path.reflected = chosen * r.W;
    }
    return path;
}

NeighbourSet PathSampler::pickNeighbours(const SurfacePoint& x1, const Vec3& normal) const {
    NeighbourSet set;
    NeighbourOptions options = restir.neighbours;
    options.count = std::min(options.count, NeighbourSet::kMax);
    set.count = previous->neighbours(x1.position, normal, options, scene.bounds().radius(), set.slots);
    return set;
}

NeighbourSet PathSampler::neighboursAt(const Camera& camera, Vec2 film, PassStatistics& count) const {
    ++count.rays;
    const std::optional<Hit> hit = tracer.intersect(Ray{camera.eye(), camera.direction(film.x, film.y)});
    if (!hit || !previous) return {};
    const SurfacePoint x1 = resolveSurfacePoint(scene, hit->triangle, hit->bary);
    const float side = glm::dot(x1.geometricNormal, camera.eye() - x1.position) >= 0.0f ? 1.0f : -1.0f;
    return pickNeighbours(x1, side * x1.geometricNormal);
}

Reservoir<LightSample> PathSampler::reuse(const SurfacePoint& x1, const Vec3& wo, const NeighbourSet& neighbours,
                                          const Reservoir<LightSample>& current, const RisOptions& ris, Rng& lightRng,
                                          PassStatistics& count, Color& chosen) const {
    constexpr int kMaxNeighbours = NeighbourSet::kMax;
    const uint32_t* slots = neighbours.slots;
    const int n = neighbours.count;
    if (n == 0) return current;  // nothing to reuse: exactly streaming RIS
    const Timer timer;

    ReuseCandidate<LightSample> inputs[kMaxNeighbours + 1];
    SurfacePoint points[kMaxNeighbours + 1];
    Vec3 views[kMaxNeighbours + 1];
    inputs[0] = {current.y, current.W, current.M, current.targetY};
    points[0] = x1;
    views[0] = wo;
    // Neighbours' targets on the geometry they were made on (the store's domain), when known.
    const RayTracer* domain = previous->domain();
    for (int i = 0; i < n; ++i) {
        const StoredReservoir& r = (*previous)[slots[i]];
        inputs[i + 1] = {r.y, r.W, r.M};
        points[i + 1] = resolveSurfacePoint(scene, r.triangle, r.bary);
        if (domain) {
            points[i + 1].position = r.domainPosition;
            points[i + 1].geometricNormal = r.domainNormal;
        }
        views[i + 1] = r.side * points[i + 1].geometricNormal;  // diffuse shading only needs the viewer's side
    }
    // p̂(y; p_i) with visibility (Eq. 14): without it the Z test would bias shadow boundaries.
    // Algorithm 3 reads only its support for i > 0, pairwise MIS its value; both read the same
    // function in every weight, so the current shading normal standing in keeps them unbiased.
    auto target = [&](const LightSample& y, size_t i) {
        const RayTracer& geometry = i > 0 && domain ? *domain : tracer;
        const LightContribution c = unshadowedContribution(points[i], views[i], lights.resolve(y), geometry, scene);
        const float t = targetFunction(c.value);
        if (!(t > 0.0f)) return 0.0f;
        ++count.rays;
        return geometry.occluded(c.shadowRay) ? 0.0f : t;
    };
    float uniforms[kMaxNeighbours + 1];
    for (int i = 0; i <= n; ++i) uniforms[i] = lightRng.next();
    const Reservoir<LightSample> s = reuseReservoirs<LightSample>(restir.weights, std::span(inputs, size_t(n + 1)),
                                                                  restir.confidenceCap * float(ris.candidates), target,
                                                                  [&](size_t i) { return uniforms[i]; });
    chosen = s.W > 0.0f ? unshadowedContribution(x1, wo, lights.resolve(s.y), tracer, scene).value : Color(0.0f);
    count.reuseNanoseconds += uint64_t(timer.seconds() * 1e9);
    return s;
}

namespace {

// Film offset of antithetic member m for the uniform offset u: point symmetry about the pixel
// centre (m = 1) and, for four rays, the two mirror images across the pixel's axes (Fig. 4a).
Vec2 mirrored(Vec2 u, int member) {
    switch (member) {
        case 1:
            return Vec2(1.0f - u.x, 1.0f - u.y);
        case 2:
            return Vec2(1.0f - u.x, u.y);
        case 3:
            return Vec2(u.x, 1.0f - u.y);
        default:
            return u;
    }
}

}  // namespace

PassStatistics samplePaths(const PathSampler& sampler, const PassContext& pass, const char* label,
                           const std::function<void(int x, int y, int s, const PathSample& path)>& visit) {
    const Scene& scene = sampler.scene;
    if (pass.camera < 0 || size_t(pass.camera) >= scene.cameras.size())
        fail(scene.source, "camera", "camera index " + std::to_string(pass.camera) + " out of range");
    const Camera& camera = scene.cameras[size_t(pass.camera)];
    const int width = camera.width(), height = camera.height();
    const int antithetic = pass.antithetic;
    if (antithetic != 0 && antithetic != 2 && antithetic != 4) fail("", "--antithetic", "must be 0, 2 or 4");
    if (antithetic > 1 && pass.spp % antithetic != 0)
        fail("", "--spp", "must be a multiple of --antithetic (" + std::to_string(antithetic) + ")");
    constexpr int kTile = kSampleTile;
    const size_t tiles = size_t((width + kTile - 1) / kTile) * size_t((height + kTile - 1) / kTile);
    Progress progress(label, pass.showProgress ? tiles : 0);
    PassStatistics total;
    std::mutex totalMutex;
    // Views of a multi-camera scene get their own streams: the camera index lives in the key's
    // high pixel bits.
    const uint64_t view = cameraKey(pass.camera);
    parallelForTiles(
        width, height, kTile,
        [&](const Tile& tile) {
            PassStatistics count;
            for (int y = tile.y0; y < tile.y1; ++y)
                for (int x = tile.x0; x < tile.x1; ++x) {
                    const uint64_t pixel = view | (uint64_t(y) * uint64_t(width) + uint64_t(x));
                    NeighbourSet shared;
                    for (int s = 0; s < pass.spp; ++s) {
                        // Antithetic groups (§6): the members of a group share every random number and
                        // mirror the film offset about the pixel centre.
                        const int group = antithetic > 1 ? s / antithetic : s,
                                  member = antithetic > 1 ? s % antithetic : 0;
                        Rng cameraRng(pass.seed, kPurposeCamera, pass.frame, pixel, uint64_t(group));
                        Rng lightRng(pass.seed, kPurposeLight, pass.frame, pixel, uint64_t(group));
                        const Vec2 u(cameraRng.next(), cameraRng.next());
                        const Vec2 film = Vec2(float(x), float(y)) + mirrored(u, member);
                        // With ReSTIR all members reuse the neighbours Q* of one member picked at random.
                        const bool share = antithetic > 1 && pass.method == Method::ReSTIR && sampler.previous &&
                                           sampler.restir.shareAntitheticNeighbours;
                        if (share && member == 0) {
                            const int chosen = std::min(int(cameraRng.next() * float(antithetic)), antithetic - 1);
                            shared =
                                sampler.neighboursAt(camera, Vec2(float(x), float(y)) + mirrored(u, chosen), count);
                        }
                        PathSample path = sampler.sample(camera, film, pass.method, pass.ris, lightRng, count,
                                                         share ? &shared : nullptr);
                        if (!isFinite(path.radiance())) {
                            ++count.nonFinite;
                            path.emitted = path.reflected = Color(0.0f);
                            path.lit = false;
                            path.reservoir.valid = false;
                        }
                        visit(x, y, s, path);
                    }
                }
            const std::lock_guard lock(totalMutex);
            total += count;
        },
        [&] {
            if (pass.showProgress) progress.advance();
        });
    return total;
}

void replayPaths(const Camera& camera, const PathChoices& choices, int spp,
                 const std::function<void(int x, int y, int s, const PathSample& path)>& visit) {
    const int width = camera.width();
    if (choices.size() != size_t(width) * size_t(camera.height()) * size_t(spp))
        fail("", "choices", "the stored path choices do not fit this pass's film and spp");
    parallelForTiles(
        width, camera.height(), kSampleTile,
        [&](const Tile& tile) {
            for (int y = tile.y0; y < tile.y1; ++y)
                for (int x = tile.x0; x < tile.x1; ++x) {
                    const size_t first = (size_t(y) * size_t(width) + size_t(x)) * size_t(spp);
                    for (int s = 0; s < spp; ++s) visit(x, y, s, choices[first + size_t(s)].path());
                }
        },
        [] {});
}

}  // namespace psdr
