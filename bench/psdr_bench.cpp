// psdr-bench: PT (B.1), RIS (B.2) and ReSTIR compared by error at equal time (the benchmark
// contract of DESIGN.md). Suite equal_time: for each scene and quantity (forward image, interior
// derivative image) the per-frame time of ReSTIR (1 spp, 4 candidates) is the budget; PT and RIS
// get as many samples per pixel as fit in it; after F frames the last frame's relative L2 error
// against a cached high-sample reference is recorded, over several seeds. The derivative suites
// of the paper's Figs. 7-9 are in gradient_suites.cpp. Writes DIR/results.jsonl and DIR/report.md.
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
#include "bench/bench_support.h"
#include "bench/gradient_suites.h"
#include "bench/inverse_suite.h"
#include "integrators/pipeline/frame_sequence.h"

namespace psdr {
namespace {

using bench::loadBenchScene;
using bench::Reference;
using bench::relativeError;

struct BenchScene {
    const char* name;
    const char* file;       // under data/scenes
    const char* block;      // the differentiated parameter block
    const char* parameter;  // selector of the interior-derivative quantity
};

// Paper analogues: Fig. 1/9 lighting (spots, dim fill, an occluded bright light) and the Oxalis-like
// painting. The derivative is taken w.r.t. a receiver's albedo (what texture recovery needs): its
// derivative image is the irradiance, so it carries all of the light-sampling noise. The Knot, Key,
// Tree and Oxalis rows of issue 9's table: their interior derivative of the bench.json parameter.
const BenchScene kScenes[] = {
    {"occluded_lights", "occluded_lights/occluded_lights.json", "floor.albedo", "floor.albedo.g"},
    {"painting", "painting/painting.json", "wall.albedo", "wall.albedo.g"},
    {"knot", "paper/knot/scene.json", "knot.translate", "knot.translate.x"},
    {"key", "paper/key/scene.json", "key.rotate", "key.rotate"},
    {"tree", "paper/tree/scene.json", "tree.rotate", "tree.rotate"},
    {"oxalis", "paper/oxalis/scene.json", "canvas.albedo", "canvas.albedo[5408].g"},
};

struct Settings {
    int resolution, frames, seeds, referenceSpp, referenceCandidates;
};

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

// Cached reference: RIS with many candidates and samples.
Reference reference(DifferentiableScene& scene, const BenchScene& b, const std::string& quantity, ad::ParamIndex k,
                    const Settings& s, const std::filesystem::path& dir) {
    const std::filesystem::path file = dir / ("reference_" + std::string(b.name) + "_" + quantity + "_" +
                                              std::to_string(s.resolution) + "_" + std::to_string(s.referenceSpp) + ".exr");
    const RenderOptions options = methodOptions(Method::RIS, s.referenceSpp / 2, s.referenceCandidates);
    return bench::cachedReference(file, [&](uint64_t seed) { return runMethod(scene, quantity, k, options, 1, seed).last; });
}

// The forward and interior-derivative comparison on the two older scenes (the budget is
// ReSTIR's time per frame; PT and RIS get the spp that fit in it).
void runForwardSuite(const Settings& s, const std::filesystem::path& dir, bench::Report& report) {
    std::string table =
        "| scene | quantity | method | spp/frame | s/frame | rel. error (mean of seeds) | error / ReSTIR | reference rel. error |\n"
        "|---|---|---|---|---|---|---|---|\n";
    for (const BenchScene& b : kScenes) {
        auto scene = loadBenchScene(std::filesystem::path(PSDR_SOURCE_DIR) / "data/scenes" / b.file, s.resolution, {b.block});
        const ad::ParamIndex k = scene->parameters().scalarIndex(b.parameter);
        for (const std::string quantity : {"forward", "interior"}) {
            const Reference ref = reference(*scene, b, quantity, k, s, dir);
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
                    const double e = relativeError(r.last, ref.image);
                    errorSum += e;
                    timeSum += r.secondsPerFrame;
                    nlohmann::json record = {{"suite", "equal_time"}, {"scene", b.name}, {"method", methodName(method)},
                                             {"quantity", quantity}, {"time_s", r.secondsPerFrame}, {"rel_error", e},
                                             {"seed", seed}, {"spp", o.spp}, {"candidates", o.ris.candidates},
                                             {"frames", s.frames}, {"resolution", s.resolution},
                                             {"reference_rel_error", ref.relativeError}};
                    if (quantity == "interior") record["parameter"] = b.parameter;
                    report.record(record);
                }
                errors[methodName(method)] = errorSum / s.seeds;
                rows.emplace_back(methodName(method), o.spp, timeSum / s.seeds, errorSum / s.seeds);
            }
            for (const auto& [name, spp, seconds, error] : rows) {
                char line[256];
                std::snprintf(line, sizeof line, "| %s | %s | %s | %d | %.4f | %.4f | %.2f | %.4f |\n", b.name, quantity.c_str(),
                              name.c_str(), spp, seconds, error, error / errors["restir"], ref.relativeError);
                table += line;
            }
            std::fprintf(stderr, "psdr-bench: %s/%s done (PT %.3f, RIS %.3f, ReSTIR %.3f)\n", b.name, quantity.c_str(),
                         errors["pt"], errors["ris"], errors["restir"]);
        }
    }
    report.markdown += "## Forward image and interior derivative (albedo)\n\n"
                       "Equal time per frame: the budget is ReSTIR's time per frame at 1 spp and 4 RIS candidates; PT "
                       "and RIS (4 candidates) get the samples per pixel that fit in it. Error: relative L2 error of "
                       "the last of " + std::to_string(s.frames) + " frames against a reference (RIS, " +
                       std::to_string(s.referenceSpp) + " spp, " + std::to_string(s.referenceCandidates) +
                       " candidates), mean over " + std::to_string(s.seeds) + " seeds; " + std::to_string(s.resolution) +
                       "² pixels. Derivatives are interior terms.\n\n" + table + "\n";
}

int runBench(const std::string& mode, const std::filesystem::path& dir, const std::vector<std::string>& only) {
    const bool quick = mode == "quick";
    const Settings forward = quick ? Settings{128, 16, 3, 512, 32} : Settings{256, 64, 5, 2048, 64};
    const bench::GradientSettings gradient = quick ? bench::GradientSettings{64, 6, 2, 2, 1, {1, 2, 4}, {0.5, 1.0, 2.0}}
                                                   : bench::GradientSettings{128, 16, 4, 4, 4, {1, 2, 4, 8}, {0.35, 0.7, 1.4, 2.8}};
    const bench::InverseSettings inverse = quick ? bench::InverseSettings{64, 1.0, 2} : bench::InverseSettings{128, 2.0, 3};
    std::filesystem::create_directories(dir);
    Timer total;
    bench::Report report;
    if (bench::selected(only, "equal_time")) runForwardSuite(forward, dir, report);
    bench::runGradientSuites(gradient, dir, report, only);
    // The inverse-rendering comparisons take longer than the rest of the quick suite together: in
    // quick mode they run only when named.
    if (!quick || !only.empty()) bench::runInverseSuites(inverse, dir, report, only);
    writeTextFile(dir / "results.jsonl", report.jsonl);
    char footer[128];
    std::snprintf(footer, sizeof footer, "Total bench time %.1f s.\n", total.seconds());
    const std::string text = "# psdr-bench " + mode + "\n\n" + report.markdown + footer;
    writeTextFile(dir / "report.md", text);
    std::printf("%s", text.c_str());
    return 0;
}

}  // namespace
}  // namespace psdr

int main(int argc, char** argv) {
    CLI::App app{"psdr-bench: PT vs RIS vs ReSTIR, error at equal time"};
    app.require_subcommand(1);
    std::string out = "bench-out";
    std::vector<std::string> only;
    for (const char* mode : {"quick", "full"}) {
        CLI::App* sub = app.add_subcommand(mode, std::string(mode) == "quick" ? "A few minutes on 2 cores" : "The full suite");
        sub->add_option("--out", out, "Output directory (results.jsonl, report.md, cached references)")->capture_default_str();
        std::vector<std::string> suites = psdr::bench::gradientSuiteNames();
        suites.insert(suites.begin(), "equal_time");
        for (const std::string& name : psdr::bench::inverseSuiteNames()) suites.push_back(name);
        sub->add_option("--only", only, "Run only these suites")->check(CLI::IsMember(suites));
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return psdr::runBench(app.get_subcommands().front()->get_name(), out, only);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "psdr-bench: error: %s\n", e.what());
        return 1;
    }
}
