// One sampled camera path of direct illumination (the non-differentiable sampling stage of
// Algorithm 4): the camera sample, the shading point p1 as a material point, the light vertex y
// drawn by PT or RIS, and its detached weight (1/p_c for PT, r.W for RIS). The forward renderer
// evaluates it in float; the gradient pipeline re-evaluates the same path on the tape.
#pragma once
#include <functional>

#include "core/rng.h"
#include "integrators/forward/direct_ris.h"

namespace psdr {

struct PathSample {
    Vec2 film{0.0f};            // film point of the camera ray
    Vec3 direction{0.0f};       // unit camera ray direction
    bool hit = false;
    uint32_t triangle = 0;      // p1 = (triangle, bary) when hit
    Vec2 bary{0.0f};
    bool lit = false;           // a light vertex with non-zero contribution was chosen (and is visible)
    LightSample y{};
    float weight = 0.0f;        // 1 / p_c(y) for PT, r.W for RIS (detached)
    Color emitted{0.0f};        // radiance of p1 itself towards the camera (or the envmap on a miss)
    Color reflected{0.0f};      // f(y) · weight: the direct-light estimate at p1
    Color radiance() const { return emitted + reflected; }
};

enum class LightStrategy { PT, RIS };

struct PathSampler {
    const Scene& scene;
    const RayTracer& tracer;
    const LightSampler& lights;

    // The camera sample at film point (sx, sy) and its light vertex, with random numbers from
    // lightRng (so the same key replays the same path).
    PathSample sample(const Camera& camera, Vec2 film, LightStrategy strategy, const RisOptions& ris,
                      Sampler& lightRng, RayCount& count) const;
};

// How an image's camera paths are drawn: one PathSample per (pixel, sample index), keyed by
// (seed, frame, camera, pixel, sample) so that a second pass over the same keys replays exactly the
// same paths (the gradient pipeline's differentiable pass relies on it).
struct ImageSampling {
    int camera = 0;
    int spp = 16;
    LightStrategy strategy = LightStrategy::RIS;
    RisOptions ris;
    uint64_t seed = 1;
    uint64_t frame = 0;
    bool showProgress = true;
    const char* label = "render";
};

// Calls visit(x, y, path) for every camera sample, in parallel over 16×16 tiles (the samples of
// one pixel on one thread, in order); returns the number of rays traced.
uint64_t samplePaths(const PathSampler& sampler, const ImageSampling& sampling,
                     const std::function<void(int x, int y, const PathSample& path)>& visit);

}  // namespace psdr
