#include "apps/cli_support.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/resources.h"
#include "core/scene_loader.h"
#include "geometry/ray_tracer.h"

namespace psdr::cli {

void checkOutputPath(const std::string& path, const std::string& option, bool image) {
    const std::filesystem::path p(path);
    if (image) {
        const std::string ext = p.extension().string();
        if (ext != ".exr" && ext != ".png" && ext != ".jpg")
            fail(path, option, "unsupported image format '" + ext + "' (use .exr or .png)");
    }
    const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
    if (!std::filesystem::is_directory(dir)) fail(path, option, "output directory does not exist");
}

void checkOutputs(const CommonArgs& args, const std::vector<std::pair<std::string, std::string>>& extra) {
    checkOutputPath(args.output, "-o", true);
    std::vector<std::pair<std::string, std::string>> outputs = {{"-o", args.output}};
    if (!args.meanOut.empty()) {
        checkOutputPath(args.meanOut, "--mean-out", true);
        outputs.emplace_back("--mean-out", args.meanOut);
    }
    if (!args.stats.empty()) {
        checkOutputPath(args.stats, "--stats", false);
        outputs.emplace_back("--stats", args.stats);
    }
    outputs.insert(outputs.end(), extra.begin(), extra.end());
    for (size_t i = 0; i < outputs.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (std::filesystem::weakly_canonical(outputs[i].second) == std::filesystem::weakly_canonical(outputs[j].second))
                fail(outputs[i].second, outputs[i].first, "is also the file of " + outputs[j].first + " (one would overwrite the other)");
}

void warnAboutPrecision(const Scene& scene, const std::string& file) {
    for (const std::string& warning : precisionWarnings(scene))
        std::fprintf(stderr, "psdr-restir: warning: %s: %s\n", file.c_str(), warning.c_str());
}

RenderOptions renderOptions(const CommonArgs& args) {
    RenderOptions options;
    options.method = parseMethod(args.method);
    options.spp = args.spp;
    options.ris.candidates = args.candidates;
    options.ris.visibilityInTarget = args.targetVisibility;
    options.seed = args.seed;
    options.camera = args.camera;
    options.restir.neighbours.count = args.neighbours;
    options.restir.neighbours.radius = args.radius;
    options.restir.neighbours.normalThreshold = args.normalThreshold;
    options.restir.confidenceCap = args.confidenceCap;
    options.restir.weights = *parseReuseWeights(args.reuseWeights);  // checked by the option
    return options;
}

SequenceOptions sequenceOptions(const CommonArgs& args) {
    SequenceOptions sequence;
    sequence.frames = args.frames;
    sequence.burnIn = args.burnIn;
    if (!args.animate.empty()) sequence.animation = parseAnimation(args.animate);
    return sequence;
}

std::unique_ptr<DifferentiableScene> loadDifferentiableScene(const CommonArgs& args, std::vector<std::string> names) {
    if (!args.animate.empty()) {
        const std::string animated = parameterBlockOf(parseAnimation(args.animate).selector);
        if (std::find(names.begin(), names.end(), animated) == names.end()) names.push_back(animated);
    }
    auto scene = std::make_unique<DifferentiableScene>(loadScene(args.scene), names);
    warnAboutPrecision(scene->scene(), args.scene);
    if (size_t(args.camera) >= scene->scene().cameras.size())
        fail(args.scene, "--camera", "the scene has " + std::to_string(scene->scene().cameras.size()) + " camera(s)");
    return scene;
}

void writeFrames(const CommonArgs& args, const SequenceResult& frames) {
    writeImage(frames.last, args.output);
    if (!args.meanOut.empty()) writeImage(frames.mean, args.meanOut);
}

void writeStats(const CommonArgs& args, double secondsLoad, const SequenceResult& frames, const nlohmann::json& extra) {
    if (args.stats.empty()) return;
    nlohmann::json stats = {{"seconds_load", secondsLoad},
                            {"seconds_render", frames.seconds},
                            {"seconds_per_frame", frames.seconds / double(frames.frames + args.burnIn)},
                            {"seconds_store_update", frames.storeSeconds},
                            {"seconds_reuse_thread", frames.reuseSeconds},
                            {"frames", frames.frames},
                            {"burn_in", args.burnIn},
                            {"spp", args.spp},
                            {"method", args.method},
                            {"candidates", args.candidates},
                            {"rays", frames.rays},
                            {"non_finite_samples", frames.nonFinite},
                            {"width", frames.last.width()},
                            {"height", frames.last.height()},
                            {"peak_rss_mb", peakRssMegabytes()}};
    stats.update(extra);
    writeTextFile(args.stats, stats.dump(2) + "\n");
}

}  // namespace psdr::cli
