#include <psdr/apps/cli_support.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <psdr/apps/cli_parse.h>
#include <psdr/core/atomic_file.h>
#include <psdr/core/error.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/core/resources.h>
#include <psdr/geometry/ray_tracer.h>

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
            if (std::filesystem::weakly_canonical(outputs[i].second) ==
                std::filesystem::weakly_canonical(outputs[j].second))
                fail(outputs[i].second, outputs[i].first,
                     "is also the file of " + outputs[j].first + " (one would overwrite the other)");
}

void warnAboutPrecision(const Scene& scene, const std::string& file) {
    for (const std::string& warning : precisionWarnings(scene))
        std::fprintf(stderr, "psdr-restir: warning: %s: %s\n", file.c_str(), warning.c_str());
}

void warnIdle(const std::string& option, const std::string& why) {
    std::fprintf(stderr, "psdr-restir: warning: %s: %s\n", option.c_str(), why.c_str());
}

void warnAboutIdleOptions(const CommonArgs& args) {
    auto given = [&](const char* option) {
        return std::find(args.given.begin(), args.given.end(), option) != args.given.end();
    };
    if (!args.animate.empty() && args.frames == 1)
        warnIdle(
            "--animate",
            "does nothing with one frame (the parameter moves after each frame but the last; give --frames 2 or more)");
    if (args.method == "pt")
        for (const char* option : {"--candidates", "--target-visibility"})
            if (given(option))
                warnIdle(option,
                         "does nothing with --method pt (one light sample per camera ray; RIS and ReSTIR use it)");
    if (args.method != "restir") {
        for (const char* option :
             {"--neighbours", "--radius", "--normal-threshold", "--confidence-cap", "--reuse-weights"})
            if (given(option)) warnIdle(option, "does nothing with --method " + args.method + " (a ReSTIR option)");
        if (args.burnIn > 0)
            warnIdle("--burn-in", "does nothing with --method " + args.method +
                                      " (nothing is reused from frame to frame; burn-in frames only take time)");
    }
}

void warnAboutUnlitViews(const DifferentiableScene& differentiable, const std::vector<int>& cameras,
                         const std::string& file) {
    // A cheap test, without occlusion, so that it never warns about a scene that is lit: 32 × 32
    // camera rays. A ray that meets the front of an emitter shows light; otherwise some emitter
    // triangle's front half-space must reach the bounding box of the shapes the rays hit, else
    // no point seen can receive light (a one-sided emitter lights only its front).
    const Scene& scene = differentiable.scene();
    if (scene.envmap) return;
    auto bright = [&](int emitter) {
        if (emitter < 0) return false;
        const Color& radiance = scene.emitters[size_t(emitter)].radiance;
        return std::max({radiance.r, radiance.g, radiance.b}) > 0.0f;
    };
    bool anyBright = false;
    for (size_t e = 0; e < scene.emitters.size(); ++e) anyBright = anyBright || bright(int(e));
    if (!anyBright) return;  // a dark scene is black on purpose
    constexpr int kRays = 32;
    for (const int c : cameras) {
        const Camera& camera = scene.cameras[size_t(c)];
        Bounds seen;  // of the shapes seen, whole
        std::set<uint32_t> hitShapes;
        bool hitAny = false, emitterSeen = false;
        for (int j = 0; j < kRays && !emitterSeen; ++j)
            for (int i = 0; i < kRays && !emitterSeen; ++i) {
                const Vec3 direction = camera.direction((float(i) + 0.5f) / kRays * float(camera.width()),
                                                        (float(j) + 0.5f) / kRays * float(camera.height()));
                const std::optional<Hit> hit = differentiable.tracer().intersect(Ray{camera.eye(), direction});
                if (!hit) continue;
                hitAny = true;
                const TriangleRef ref = scene.locate(hit->triangle);
                const Shape& shape = scene.shapes[ref.shape];
                if (bright(shape.emitter) && glm::dot(shape.mesh.areaNormal(ref.local), direction) < 0.0f)
                    emitterSeen = true;
                if (hitShapes.insert(ref.shape).second)
                    for (const Vec3& p : shape.mesh.positions) seen.extend(p);
            }
        if (emitterSeen) continue;
        const std::string view = scene.cameras.size() > 1 ? "camera " + std::to_string(c) : "the camera";
        if (!hitAny) {
            std::fprintf(stderr,
                         "psdr-restir: warning: %s: %s sees no surface and the scene has no environment map: the image "
                         "is black\n",
                         file.c_str(), view.c_str());
            continue;
        }
        bool lit = false;
        for (size_t e = 0; e < scene.emitters.size() && !lit; ++e) {
            if (!bright(int(e))) continue;
            const TriangleMesh& mesh = scene.shapes[size_t(scene.emitters[e].mesh)].mesh;
            for (size_t t = 0; t < mesh.triangleCount() && !lit; ++t) {
                const Vec3 n = mesh.areaNormal(t), p = mesh.positions[mesh.triangles[t].x];
                for (int corner = 0; corner < 8 && !lit; ++corner) {
                    const Vec3 q((corner & 1) ? seen.upper.x : seen.lower.x, (corner & 2) ? seen.upper.y : seen.lower.y,
                                 (corner & 4) ? seen.upper.z : seen.lower.z);
                    lit = glm::dot(q - p, n) > 0.0f;
                }
            }
        }
        if (!lit)
            std::fprintf(stderr,
                         "psdr-restir: warning: %s: every emitter faces away from what %s sees: the image shows no "
                         "reflected light\n",
                         file.c_str(), view.c_str());
    }
}

SceneLoadOptions sceneLoadOptions(const std::string& resolution, const std::vector<std::string>& defines) {
    SceneLoadOptions options;
    if (!resolution.empty()) options.resolution = parseFilmSize(resolution);
    for (const std::string& define : defines) {
        const size_t equals = define.find('=');  // checked by the option
        if (!options.defines.emplace(define.substr(0, equals), define.substr(equals + 1)).second)
            fail("", "-D", "'" + define.substr(0, equals) + "' is given twice");
    }
    return options;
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
    auto scene = std::make_unique<DifferentiableScene>(
        loadScene(args.scene, sceneLoadOptions(args.resolution, args.defines)), names);
    warnAboutPrecision(scene->scene(), args.scene);
    if (size_t(args.camera) >= scene->scene().cameras.size())
        fail(args.scene, "--camera", "the scene has " + std::to_string(scene->scene().cameras.size()) + " camera(s)");
    warnAboutUnlitViews(*scene, {args.camera}, args.scene);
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
