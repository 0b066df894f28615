// psdr-restir render: forward rendering of a scene to an image.
#include "apps/cli_support.h"
#include "core/error.h"
#include "core/light_sampler.h"
#include "core/parallel.h"
#include "core/resources.h"
#include "core/scene_loader.h"
#include "geometry/ray_tracer.h"

namespace psdr::cli {

int runRender(const RenderArgs& args) {
    checkOutputPath(args.output, "-o", true);
    if (!args.stats.empty()) checkOutputPath(args.stats, "--stats", false);
    const RenderOptions options = renderOptions(args);
    const ThreadLimit threads(args.threads);

    Timer loadTimer;
    const Scene scene = loadScene(args.scene);
    if (size_t(args.camera) >= scene.cameras.size())
        fail(args.scene, "--camera", "the scene has " + std::to_string(scene.cameras.size()) + " camera(s)");
    const RayTracer tracer(scene);
    const LightSampler lights(scene);
    const double secondsLoad = loadTimer.seconds();

    const RenderResult result = ForwardRenderer(scene, tracer, lights).render(options);
    writeImage(result.image, args.output);
    writeStats(args, secondsLoad, result.seconds, result.rays, result.image.width(), result.image.height());
    return 0;
}

}  // namespace psdr::cli
