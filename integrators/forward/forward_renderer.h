// Forward rendering of direct illumination: box-filtered camera rays, emission seen directly, and
// one bounce of emitted light estimated by PT (B.1), RIS (B.2) or ReSTIR (RIS, then reuse of the
// previous frame's reservoirs), one PathSample per camera ray.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include "core/image.h"
#include "integrators/forward/path_sample.h"

namespace psdr {

Method parseMethod(const std::string& name);  // "pt" | "ris" | "restir"; throws psdr::Error
std::string methodName(Method method);

struct RenderOptions {
    Method method = Method::RIS;
    int spp = 16;
    RisOptions ris;
    RestirOptions restir;
    int antithetic = 0;  // 0, 2 or 4 correlated camera rays per group (§6); spp must be a multiple
    uint64_t seed = 1;
    uint64_t frame = 0;     // part of every random-number key (successive frames differ)
    int camera = 0;         // index into Scene::cameras
    bool showProgress = true;
};

// Memory a pass over this film needs: per-pixel double sums and the image, plus one stored
// reservoir per pixel sample when the pass keeps them (ReSTIR). Passes check it against the
// available memory before allocating (requireMemory), so a huge film fails up front.
double filmBytes(const Camera& camera, int spp, bool storeReservoirs);
std::string filmDescription(const Camera& camera, int spp);  // "a 640x480 film at 16 spp"

struct RenderResult {
    Image image;
    uint64_t rays = 0;
    double seconds = 0.0;
    double reuseSeconds = 0.0;  // thread time in neighbour search and merging (ReSTIR)
    uint64_t nonFinite = 0;     // samples dropped because their value was not finite
};

class ForwardRenderer {
public:
    ForwardRenderer(const Scene& scene, const RayTracer& tracer, const LightSampler& lights)
        : scene_(scene), tracer_(tracer), lights_(lights) {}

    // With ReSTIR, `previous` is the store reused from (null or empty: plain RIS) and `next`, when
    // given, receives this pass's reservoirs (one slot per pixel sample).
    RenderResult render(const RenderOptions& options, const ReservoirStore* previous = nullptr,
                        ReservoirStore* next = nullptr) const;

    // Radiance of one camera ray through film point (sx, sy): emission seen + direct light.
    Color radiance(const Camera& camera, float sx, float sy, const RenderOptions& options, Rng& lightRng,
                   PassStatistics& count) const;

    // How a pass with these options draws its camera paths (every pass over the same options
    // replays the same paths).
    static ImageSampling sampling(const RenderOptions& options, const char* label);

private:
    const Scene& scene_;
    const RayTracer& tracer_;
    const LightSampler& lights_;
};

}  // namespace psdr
