// One sampled camera path of direct illumination (the non-differentiable sampling stage of
// Algorithm 4): the camera sample, the shading point p1 as a material point, the light vertex y
// drawn by PT, RIS or ReSTIR, and its detached weight (1/p_c for PT, r.W otherwise). The forward
// renderer evaluates it in float; the gradient pipeline re-evaluates the same path on the tape.
#pragma once
#include <functional>

#include <psdr/core/rng.h>
#include <psdr/integrators/forward/pass_context.h>
#include <psdr/reservoir/reservoir_store.h>
#include <psdr/reservoir/spatiotemporal_reuse.h>

namespace psdr {

struct PathSample {
    Vec2 film{0.0f};       // film point of the camera ray
    Vec3 direction{0.0f};  // unit camera ray direction
    bool hit = false;
    uint32_t triangle = 0;  // p1 = (triangle, bary) when hit
    Vec2 bary{0.0f};
    bool lit = false;  // a light vertex with non-zero contribution was chosen (and is visible)
    LightSample y{};
    float weight = 0.0f;        // 1 / p_c(y) for PT, r.W for RIS (detached)
    Color emitted{0.0f};        // radiance of p1 itself towards the camera (or the envmap on a miss)
    Color reflected{0.0f};      // f(y) · weight: the direct-light estimate at p1
    StoredReservoir reservoir;  // RIS/ReSTIR: the reservoir at p1, for the next step's reuse
    Color radiance() const { return emitted + reflected; }
};

// Spatiotemporal reuse (Algorithm 3) of the previous step's reservoirs.
// "auto" | "algorithm3" | "pairwise"; nullopt for anything else.
std::optional<ReuseWeights> parseReuseWeights(const std::string& name);

struct RestirOptions {
    NeighbourOptions neighbours;
    float confidenceCap = 2.0f;             // cap on a reused reservoir's M, in multiples of the candidate count
    bool shareAntitheticNeighbours = true;  // one neighbour set Q* for all antithetic paths (Eq. 28-29)
    ReuseWeights weights = ReuseWeights::Pairwise;  // how reused reservoirs are weighted (docs/restir.md)
};

// A neighbour set Q picked once and imposed on several paths (the antithetic Q* of §6).
struct NeighbourSet {
    static constexpr int kMax = 32;
    int count = 0;
    uint32_t slots[kMax];
};

struct PathSampler {
    const Scene& scene;
    const RayTracer& tracer;
    const LightSampler& lights;
    const ReservoirStore* previous = nullptr;  // ReSTIR: the store reused from (read only)
    RestirOptions restir{};

    // The camera sample at film point (sx, sy) and its light vertex, with random numbers from
    // lightRng (so the same key replays the same path).
    // `forced`, when given, replaces the path's own neighbour search (antithetic Q*).
    PathSample sample(const Camera& camera, Vec2 film, Method strategy, const RisOptions& ris, Rng& lightRng,
                      PassStatistics& count, const NeighbourSet* forced = nullptr) const;

    // PickNeighbors at the shading point seen through a film point (empty on a miss).
    NeighbourSet neighboursAt(const Camera& camera, Vec2 film, PassStatistics& count) const;

private:
    // Algorithm 3 at p1 with the previous store's neighbours; `chosen` receives f(s.y).
    Reservoir<LightSample> reuse(const SurfacePoint& x1, const Vec3& wo, const NeighbourSet& neighbours,
                                 const Reservoir<LightSample>& current, const RisOptions& ris, Rng& lightRng,
                                 PassStatistics& count, Color& chosen) const;
    NeighbourSet pickNeighbours(const SurfacePoint& x1, const Vec3& normal) const;
};

// The sampling pass's choices for one camera sample: what the differentiable pass reads of the
// path (the shading point, the selected light sample and its weight r.W or 1/p_c), so that it can
// record the path's contribution without drawing it again (no camera ray, no candidates, no reuse).
struct PathChoice {
    Vec3 direction{0.0f};
    Vec2 bary{0.0f};
    uint32_t triangle = 0;
    LightSample y{};
    float weight = 0.0f;
    bool hit = false, lit = false;

    static PathChoice of(const PathSample& path) {
        return {.direction = path.direction,
                .bary = path.bary,
                .triangle = path.triangle,
                .y = path.y,
                .weight = path.weight,
                .hit = path.hit,
                .lit = path.lit};
    }
    // The path with these choices (its radiance and reservoir are not kept).
    PathSample path() const {
        PathSample p;
        p.direction = direction;
        p.hit = hit;
        p.triangle = triangle;
        p.bary = bary;
        p.lit = lit;
        p.y = y;
        p.weight = weight;
        return p;
    }
};

// The choices of every camera sample of one pass, slot (y·W + x)·spp + s, with the context they
// were drawn in: only a pass over the same context replays them.
class PathChoices {
public:
    void reset(const PassContext& pass, size_t slots) {
        pass_ = pass;
        choices_.assign(slots, PathChoice{});
    }
    bool madeFor(const PassContext& pass) const { return !choices_.empty() && pass_.drawsLike(pass); }
    PathChoice& operator[](size_t slot) { return choices_[slot]; }
    const PathChoice& operator[](size_t slot) const { return choices_[slot]; }
    size_t size() const { return choices_.size(); }

private:
    PassContext pass_;
    std::vector<PathChoice> choices_;
};

// One camera sample of a pass: sample s of pixel (x, y) and the path it drew.
struct CameraSample {
    int x, y, s;
    const PathSample& path;
};

// Side of the square tiles samplePaths hands to threads.
constexpr int kSampleTile = 16;

// Calls visit(x, y, s, path) for every camera sample s of every pixel of the pass's camera, keyed
// by (seed, frame, camera, pixel, s) so that a second pass over the same context replays exactly
// the same paths (the gradient pipeline's differentiable pass relies on it), in parallel over
// kSampleTile² tiles (all samples of one tile on one thread, in order); returns what the pass did.
// A path whose radiance is not finite is visited as a black path (not lit, no reservoir) and
// counted in nonFinite. The reservoir slot of a sample is (y·width + x)·spp + s.
PassStatistics samplePaths(const PathSampler& sampler, const PassContext& pass, const char* label,
                           const std::function<void(int x, int y, int s, const PathSample& path)>& visit);

// Calls visit(x, y, s, path) for the paths a pass over `choices`' context drew, in samplePaths'
// tiles and order, from the stored choices (nothing is traced or sampled).
void replayPaths(const Camera& camera, const PathChoices& choices, int spp,
                 const std::function<void(int x, int y, int s, const PathSample& path)>& visit);

}  // namespace psdr
