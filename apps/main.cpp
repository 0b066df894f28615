// psdr-restir: the command line (DESIGN.md, CONTRACT: command line). Thin: parse, load, call the
// library, write files. Every failure is one line on stderr and a non-zero exit.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/light_sampler.h"
#include "core/parallel.h"
#include "core/resources.h"
#include "core/scene_loader.h"
#include "geometry/ray_tracer.h"
#include "integrators/forward/forward_renderer.h"

#ifndef PSDR_VERSION
#define PSDR_VERSION "0.0.0"
#endif

namespace {

struct RenderArgs {
    std::string scene, output, method = "ris", stats;
    int spp = 16, candidates = 8, threads = 0, camera = 0;
    uint64_t seed = 1;
    bool targetVisibility = true;
};

void checkOutputPath(const std::string& path, const std::string& option) {
    const std::filesystem::path p(path);
    if (option == "-o") {
        const std::string ext = p.extension().string();
        if (ext != ".exr" && ext != ".png" && ext != ".jpg")
            psdr::fail(path, option, "unsupported image format '" + ext + "' (use .exr or .png)");
    }
    const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
    if (!std::filesystem::is_directory(dir)) psdr::fail(path, option, "output directory does not exist");
}

int runRender(const RenderArgs& args) {
    checkOutputPath(args.output, "-o");
    if (!args.stats.empty()) checkOutputPath(args.stats, "--stats");
    psdr::ThreadLimit threads(args.threads);

    psdr::Timer loadTimer;
    psdr::Scene scene = psdr::loadScene(args.scene);
    psdr::RayTracer tracer(scene);
    psdr::LightSampler lights(scene);
    const double secondsLoad = loadTimer.seconds();

    psdr::RenderOptions options;
    options.method = psdr::parseMethod(args.method);
    options.spp = args.spp;
    options.ris.candidates = args.candidates;
    options.ris.visibilityInTarget = args.targetVisibility;
    options.seed = args.seed;
    options.camera = args.camera;
    if (size_t(args.camera) >= scene.cameras.size())
        psdr::fail(args.scene, "--camera", "the scene has " + std::to_string(scene.cameras.size()) + " camera(s)");

    const psdr::RenderResult result = psdr::ForwardRenderer(scene, tracer, lights).render(options);
    psdr::writeImage(result.image, args.output);

    if (!args.stats.empty()) {
        nlohmann::json stats = {{"seconds_load", secondsLoad},
                                {"seconds_render", result.seconds},
                                {"seconds_per_frame", result.seconds},
                                {"frames", 1},
                                {"spp", args.spp},
                                {"method", args.method},
                                {"candidates", args.candidates},
                                {"rays", result.rays},
                                {"width", result.image.width()},
                                {"height", result.image.height()},
                                {"peak_rss_mb", psdr::peakRssMegabytes()}};
        psdr::writeTextFile(args.stats, stats.dump(2) + "\n");
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"psdr-restir: physics-based differentiable rendering of direct illumination with ReSTIR"};
    app.set_version_flag("--version", std::string("psdr-restir ") + PSDR_VERSION);
    app.require_subcommand(1);

    RenderArgs render;
    CLI::App* renderCmd = app.add_subcommand("render", "Render a scene (JSON or glTF) to an EXR or PNG image");
    renderCmd->add_option("scene", render.scene, "Scene file (.json, .gltf, .glb)")->required();
    renderCmd->add_option("-o,--output", render.output, "Output image (.exr linear, .png sRGB)")->required();
    renderCmd->add_option("--spp", render.spp, "Samples (camera rays) per pixel")->check(CLI::Range(1, 1 << 20))->capture_default_str();
    renderCmd->add_option("--method", render.method, "Light sampling: pt (B.1) or ris (B.2)")
        ->check(CLI::IsMember({"pt", "ris", "restir"}))->capture_default_str();
    renderCmd->add_option("--candidates", render.candidates, "RIS candidates M per shading point")
        ->check(CLI::Range(1, 1 << 16))->capture_default_str();
    renderCmd->add_option("--target-visibility", render.targetVisibility,
                          "RIS target with visibility (Eq. 14: 1) or without (Eq. 17: 0)")->capture_default_str();
    renderCmd->add_option("--camera", render.camera, "Index of the scene camera to render")->check(CLI::NonNegativeNumber)->capture_default_str();
    renderCmd->add_option("--seed", render.seed, "Random seed (images are identical for a seed at any thread count)")->capture_default_str();
    renderCmd->add_option("--threads", render.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber)->capture_default_str();
    renderCmd->add_option("--stats", render.stats, "Write timings, ray count and peak memory as JSON");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (renderCmd->parsed()) return runRender(render);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "psdr-restir: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psdr-restir: internal error: %s\n", e.what());
        return 2;
    }
    return 0;
}
