// Forward rendering of direct illumination: box-filtered camera rays, emission seen directly, and
// one bounce of emitted light estimated by PT (B.1) or RIS (B.2), one PathSample per camera ray.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include "core/image.h"
#include "integrators/forward/path_sample.h"

namespace psdr {

enum class Method { PT, RIS, ReSTIR };
Method parseMethod(const std::string& name);  // "pt" | "ris" | "restir"; throws psdr::Error
std::string methodName(Method method);

struct RenderOptions {
    Method method = Method::RIS;
    int spp = 16;
    RisOptions ris;
    uint64_t seed = 1;
    uint64_t frame = 0;     // part of every random-number key (successive frames differ)
    int camera = 0;         // index into Scene::cameras
    bool showProgress = true;
};

struct RenderResult {
    Image image;
    uint64_t rays = 0;
    double seconds = 0.0;
};

class ForwardRenderer {
public:
    ForwardRenderer(const Scene& scene, const RayTracer& tracer, const LightSampler& lights)
        : scene_(scene), tracer_(tracer), lights_(lights) {}

    RenderResult render(const RenderOptions& options) const;

    // Radiance of one camera ray through film point (sx, sy): emission seen + direct light.
    Color radiance(const Camera& camera, float sx, float sy, const RenderOptions& options, Sampler& lightRng,
                   RayCount& count) const;

    // The light strategy of a method (ReSTIR's initial candidates are RIS).
    static LightStrategy strategy(Method method) { return method == Method::PT ? LightStrategy::PT : LightStrategy::RIS; }
    // How a pass with these options draws its camera paths (every pass over the same options
    // replays the same paths).
    static ImageSampling sampling(const RenderOptions& options, const char* label);

private:
    const Scene& scene_;
    const RayTracer& tracer_;
    const LightSampler& lights_;
};

}  // namespace psdr
