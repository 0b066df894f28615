// psdr-bench: PT (B.1), RIS (B.2) and ReSTIR compared by error at equal time (the benchmark
// contract of DESIGN.md). For each scene and quantity (forward image, interior derivative image)
// the per-frame time of ReSTIR (1 spp, 4 candidates) is the budget; PT and RIS get as many samples
// per pixel as fit in it; after F frames the last frame's relative L2 error against a cached
// high-sample reference is recorded, over several seeds. Writes DIR/results.jsonl and DIR/report.md.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/resources.h"
#include "core/scene_loader.h"
#include "integrators/pipeline/frame_sequence.h"

namespace psdr {
namespace {

struct BenchScene {
    const char* name;
    const char* file;       // under data/scenes
    const char* parameter;  // selector of the interior-derivative quantity
};

// Paper analogues: Fig. 1/9 lighting (spots, dim fill, an occluded bright light) and the Oxalis-like
// painting. The derivative is taken w.r.t. a receiver's albedo (what texture recovery needs): its
// derivative image is the irradiance, so it carries all of the light-sampling noise.
const BenchScene kScenes[] = {
    {"occluded_lights", "occluded_lights/occluded_lights.json", "floor.albedo.g"},
    {"painting", "painting/painting.json", "wall.albedo.g"},
};

struct Settings {
    int resolution, frames, seeds, referenceSpp, referenceCandidates;
};

double relativeError(const Image& a, const Image& reference) {
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < a.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = double(a[i][c]) - double(reference[i][c]);
            num += d * d;
            den += double(reference[i][c]) * reference[i][c];
        }
    return den > 0.0 ? std::sqrt(num / den) : 0.0;
}

std::unique_ptr<DifferentiableScene> loadBenchScene(const BenchScene& b, int resolution) {
    Scene scene = loadScene(std::string(PSDR_SOURCE_DIR) + "/data/scenes/" + b.file);
    const Camera& c = scene.cameras[0];
    scene.cameras[0] = Camera(c.eye(), c.eye() + c.forward(), c.up(), c.fovYDegrees(), resolution, resolution);
    std::string block = b.parameter;
    block.resize(block.rfind('.'));
    return std::make_unique<DifferentiableScene>(std::move(scene), std::vector<std::string>{block});
}

// One frame sequence of a method on a quantity: last frame and seconds per frame.
struct Run {
    Image last;
    double secondsPerFrame;
};

Run runMethod(DifferentiableScene& scene, const std::string& quantity, ad::ParamIndex k, RenderOptions options,
              int frames, uint64_t seed) {
    options.seed = seed;
    options.showProgress = false;
    SequenceOptions sequence;
    sequence.frames = frames;
    const SequenceResult r = quantity == "forward" ? renderSequence(scene, options, sequence)
                                                   : derivativeSequence(scene, k, GradientOptions(options), sequence);
    return {r.last, r.seconds / frames};
}

RenderOptions methodOptions(Method method, int spp, int candidates) {
    RenderOptions o;
    o.method = method;
    o.spp = spp;
    o.ris.candidates = candidates;
    return o;
}

// Cached reference (RIS with many candidates and samples), with its own relative standard error
// estimated from two independent halves.
Image reference(DifferentiableScene& scene, const BenchScene& b, const std::string& quantity, ad::ParamIndex k,
                const Settings& s, const std::filesystem::path& dir, double* referenceError) {
    const std::filesystem::path file = dir / ("reference_" + std::string(b.name) + "_" + quantity + "_" +
                                              std::to_string(s.resolution) + "_" + std::to_string(s.referenceSpp) + ".exr");
    const RenderOptions options = methodOptions(Method::RIS, s.referenceSpp / 2, s.referenceCandidates);
    auto half = [&](uint64_t seed) { return runMethod(scene, quantity, k, options, 1, seed).last; };
    Image a, bImage;
    if (std::filesystem::exists(file)) {
        const Image cached = readImage(file);
        *referenceError = -1.0;  // not re-estimated for a cached reference
        return cached;
    }
    std::fprintf(stderr, "psdr-bench: reference %s/%s (%d spp, %d candidates)\n", b.name, quantity.c_str(),
                 s.referenceSpp, s.referenceCandidates);
    a = half(1000001);
    bImage = half(1000002);
    Image mean(a.width(), a.height());
    for (size_t i = 0; i < a.pixelCount(); ++i) mean[i] = 0.5f * (a[i] + bImage[i]);
    // The halves differ by 2× the mean's error (in expectation, for independent halves).
    *referenceError = 0.5 * relativeError(a, bImage) * std::sqrt(0.5);
    writeImage(mean, file);
    return mean;
}

int runSuite(const std::string& mode, const std::filesystem::path& dir) {
    const Settings s = mode == "quick" ? Settings{128, 16, 3, 512, 32} : Settings{256, 64, 5, 2048, 64};
    std::filesystem::create_directories(dir);
    std::string jsonl;
    std::string table =
        "| scene | quantity | method | spp/frame | s/frame | rel. error (mean of seeds) | error / ReSTIR | reference rel. error |\n"
        "|---|---|---|---|---|---|---|---|\n";
    Timer total;
    for (const BenchScene& b : kScenes) {
        auto scene = loadBenchScene(b, s.resolution);
        const ad::ParamIndex k = scene->parameters().scalarIndex(b.parameter);
        for (const std::string quantity : {"forward", "interior"}) {
            double referenceError = 0.0;
            const Image ref = reference(*scene, b, quantity, k, s, dir, &referenceError);
            // Budget: ReSTIR's time per frame at 1 spp and 4 candidates over a whole sequence (its
            // frames get dearer as the store fills); baselines scale linearly in spp from a 1-spp run.
            const RenderOptions restir = methodOptions(Method::ReSTIR, 1, 4);
            const double budget = runMethod(*scene, quantity, k, restir, s.frames, 7).secondsPerFrame;
            std::map<std::string, double> errors;
            std::vector<std::tuple<std::string, int, double, double>> rows;
            for (Method method : {Method::PT, Method::RIS, Method::ReSTIR}) {
                RenderOptions o = method == Method::ReSTIR ? restir : methodOptions(method, 1, 4);
                if (method != Method::ReSTIR) {
                    const double t1 = runMethod(*scene, quantity, k, o, 8, 9).secondsPerFrame;
                    o.spp = std::max(1, int(std::lround(budget / t1)));
                }
                double errorSum = 0.0, timeSum = 0.0;
                for (int seed = 1; seed <= s.seeds; ++seed) {
                    const Run r = runMethod(*scene, quantity, k, o, s.frames, uint64_t(seed));
                    const double e = relativeError(r.last, ref);
                    errorSum += e;
                    timeSum += r.secondsPerFrame;
                    nlohmann::json record = {{"scene", b.name}, {"method", methodName(method)}, {"quantity", quantity},
                                             {"time_s", r.secondsPerFrame}, {"rel_error", e}, {"seed", seed},
                                             {"spp", o.spp}, {"candidates", o.ris.candidates}, {"frames", s.frames},
                                             {"resolution", s.resolution}, {"reference_rel_error", referenceError}};
                    if (quantity == "interior") record["parameter"] = b.parameter;
                    jsonl += record.dump() + "\n";
                }
                errors[methodName(method)] = errorSum / s.seeds;
                rows.emplace_back(methodName(method), o.spp, timeSum / s.seeds, errorSum / s.seeds);
            }
            for (const auto& [name, spp, seconds, error] : rows) {
                char line[256];
                std::snprintf(line, sizeof line, "| %s | %s | %s | %d | %.4f | %.4f | %.2f | %s |\n", b.name, quantity.c_str(),
                              name.c_str(), spp, seconds, error, error / errors["restir"],
                              referenceError < 0.0 ? "cached" : std::to_string(referenceError).substr(0, 6).c_str());
                table += line;
            }
            std::fprintf(stderr, "psdr-bench: %s/%s done (PT %.3f, RIS %.3f, ReSTIR %.3f)\n", b.name, quantity.c_str(),
                         errors["pt"], errors["ris"], errors["restir"]);
        }
    }
    writeTextFile(dir / "results.jsonl", jsonl);
    std::string report = "# psdr-bench " + mode + "\n\n";
    report += "Equal time per frame: the budget is ReSTIR's time per frame at 1 spp and 4 RIS candidates; PT and RIS (4 "
              "candidates) get the samples per pixel that fit in it. Error: relative L2 error of the last of " +
              std::to_string(s.frames) + " frames against a reference (RIS, " + std::to_string(s.referenceSpp) + " spp, " +
              std::to_string(s.referenceCandidates) + " candidates), mean over " + std::to_string(s.seeds) +
              " seeds; " + std::to_string(s.resolution) + "² pixels. Derivatives are interior terms.\n\n" + table;
    char footer[128];
    std::snprintf(footer, sizeof footer, "\nTotal bench time %.1f s.\n", total.seconds());
    report += footer;
    writeTextFile(dir / "report.md", report);
    std::printf("%s", report.c_str());
    return 0;
}

}  // namespace
}  // namespace psdr

int main(int argc, char** argv) {
    CLI::App app{"psdr-bench: PT vs RIS vs ReSTIR, error at equal time"};
    app.require_subcommand(1);
    std::string out = "bench-out";
    for (const char* mode : {"quick", "full"}) {
        CLI::App* sub = app.add_subcommand(mode, std::string(mode) == "quick" ? "A few minutes on 2 cores" : "The full suite");
        sub->add_option("--out", out, "Output directory (results.jsonl, report.md, cached references)")->capture_default_str();
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return psdr::runSuite(app.get_subcommands().front()->get_name(), out);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "psdr-bench: error: %s\n", e.what());
        return 1;
    }
}
