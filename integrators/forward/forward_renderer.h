// Forward rendering of direct illumination: box-filtered camera rays, emission seen directly, and
// one bounce of emitted light estimated by PT (B.1), RIS (B.2) or ReSTIR (RIS, then reuse of the
// previous frame's reservoirs), one PathSample per camera ray.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <psdr/core/image.h>
#include <psdr/integrators/forward/path_sample.h>

namespace psdr {

Method parseMethod(const std::string& name);  // "pt" | "ris" | "restir"; throws psdr::Error
std::string methodName(Method method);

// A forward render's options: its pass context (light sampling, spp, antithetic groups, keys)
// and how ReSTIR reuses the previous store.
struct RenderOptions : PassContext {
    RestirOptions restir;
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
    // given, receives this pass's reservoirs (one slot per pixel sample). `choices`, when given,
    // receives every sample's path choices, for a differentiable pass to replay.
    RenderResult render(const RenderOptions& options, const ReservoirStore* previous = nullptr,
                        ReservoirStore* next = nullptr, PathChoices* choices = nullptr) const;

    // Radiance of one camera ray through film point (sx, sy): emission seen + direct light.
    Color radiance(const Camera& camera, float sx, float sy, const RenderOptions& options, Rng& lightRng,
                   PassStatistics& count) const;

private:
    const Scene& scene_;
    const RayTracer& tracer_;
    const LightSampler& lights_;
};

}  // namespace psdr
