// Loads a scene, renders it with RIS and prints the mean pixel value: the smallest useful
// program against the installed psdr-restir library.
#include <cstdio>

#include <psdr/core/error.h>
#include <psdr/core/light_sampler.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/geometry/ray_tracer.h>
#include <psdr/integrators/forward/forward_renderer.h>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: render_scene SCENE.json\n");
        return 2;
    }
    try {
        const psdr::Scene scene = psdr::loadScene(argv[1]);
        const psdr::RayTracer tracer(scene);
        const psdr::LightSampler lights(scene);
        psdr::RenderOptions options;
        options.method = psdr::Method::RIS;
        options.spp = 4;
        options.showProgress = false;
        const psdr::RenderResult result = psdr::ForwardRenderer(scene, tracer, lights).render(options);
        const psdr::Color mean = result.image.mean();
        std::printf("%dx%d mean %.6f %.6f %.6f\n", result.image.width(), result.image.height(), mean.x, mean.y, mean.z);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "render_scene: %s\n", e.what());
        return 1;
    }
    return 0;
}
