// Loads a scene, renders it with RIS and prints the mean pixel value: the smallest useful
// program against the installed psdr-restir library.
#include <cstdio>
#include <psdr/psdr.h>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: render_scene SCENE.json\n");
        return 2;
    }
    try {
        psdr::Session session = psdr::Session::fromFile(argv[1], {});
        psdr::GradientOptions options;
        options.method = psdr::Method::RIS;
        options.spp = 4;
        options.showProgress = false;
        const psdr::Image image = session.render(options);
        const psdr::Color mean = image.mean();
        std::printf("%dx%d mean %.6f %.6f %.6f\n", image.width(), image.height(), mean.x, mean.y, mean.z);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "render_scene: %s\n", e.what());
        return 1;
    }
    return 0;
}
