// psdr-bench-reuse: issue 23's reuse study. ReSTIR's reuse settings (weights, confidence cap,
// neighbour count and radius) against RIS at equal spp and candidates, on the forward image and a
// derivative image, measured in the bright 10 % of the reference's pixels and in the other 90 %
// apart (a reuse can win where light selection is the noise and lose where one light dominates),
// for the last frame and for the mean over the frames. ReSTIR runs at steady state: its burn-in is
// twice the largest confidence cap studied, in frames.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <psdr/core/atomic_file.h>
#include <psdr/integrators/pipeline/frame_sequence.h>
#include "bench/bench_support.h"

namespace psdr::bench {
namespace {

struct StudyScene {
    std::string name, file, parameter;
    std::vector<std::string> blocks;
};

struct Setting {
    std::string name;
    Method method = Method::ReSTIR;
    ReuseWeights weights = ReuseWeights::Algorithm3;
    float cap = 20.0f;
    int neighbours = 4;
    float radius = 0.05f;
};

struct StudyOptions {
    int resolution = 64, spp = 4, candidates = 8, frames = 32, burnIn = 40, seeds = 2, referenceSpp = 4096;
    std::vector<std::string> scenes;
    std::filesystem::path out = "bench-reuse";
};

std::vector<StudyScene> studyScenes() {
    const std::string paper = std::string(PSDR_SOURCE_DIR) + "/data/scenes/paper/";
    return {
        {"many_lights",
         std::string(PSDR_SOURCE_DIR) + "/data/scenes/many_lights/many_lights.json",
         "blocker.translate.x",
         {"blocker.translate"}},
        {"knot", paper + "knot/scene.json", "knot.translate.x", {"knot.translate"}},
        {"key", paper + "key/scene.json", "key.rotate", {"key.rotate"}},
        {"tree", paper + "tree/scene.json", "tree.rotate", {"tree.rotate"}},
        {"oxalis", paper + "oxalis/scene.json", "", {}},
    };
}

std::vector<Setting> settings() {
    std::vector<Setting> all{{"ris", Method::RIS}};
    for (ReuseWeights w : {ReuseWeights::Algorithm3, ReuseWeights::Pairwise})
        for (float cap : {20.0f, 8.0f, 4.0f, 2.0f, 1.0f}) {
            const char* weights = w == ReuseWeights::Pairwise ? "pairwise" : "alg3";
            all.push_back({std::string(weights) + "_cap" + std::to_string(int(cap)), Method::ReSTIR, w, cap});
        }
    for (int k : {2, 8})
        all.push_back({"pairwise_cap2_k" + std::to_string(k), Method::ReSTIR, ReuseWeights::Pairwise, 2.0f, k});
    all.push_back({"pairwise_cap2_r0.02", Method::ReSTIR, ReuseWeights::Pairwise, 2.0f, 4, 0.02f});
    return all;
}

GradientOptions gradientOptions(const Setting& s, const StudyOptions& study, int spp, uint64_t seed, bool derivative) {
    RenderOptions o;
    o.method = s.method;
    o.spp = spp;
    o.seed = seed;
    o.ris.candidates = study.candidates;
    o.showProgress = false;
    o.restir.weights = s.weights;
    o.restir.confidenceCap = s.cap;
    o.restir.neighbours.count = s.neighbours;
    o.restir.neighbours.radius = s.radius;
    return GradientOptions(o, derivative ? GradientTerms::all() : GradientTerms{.interior = true});
}

SequenceResult runSequence(DifferentiableScene& scene, ad::ParamIndex k, const GradientOptions& o, bool derivative,
                           int frames, int burnIn) {
    SequenceOptions sequence;
    sequence.frames = frames;
    sequence.burnIn = o.method == Method::ReSTIR ? burnIn : 0;
    return derivative ? derivativeSequence(scene, k, o, sequence) : renderSequence(scene, o, sequence);
}

// The pixels of the bright region: the brightest 10 % of the reference by mean |channel|.
std::vector<bool> brightMask(const Image& reference) {
    std::vector<float> level(reference.pixelCount());
    for (size_t i = 0; i < level.size(); ++i)
        level[i] = (std::abs(reference[i][0]) + std::abs(reference[i][1]) + std::abs(reference[i][2])) / 3.0f;
    std::vector<float> sorted = level;
    const size_t cut = sorted.size() - sorted.size() / 10;
    std::nth_element(sorted.begin(), sorted.begin() + long(cut), sorted.end());
    std::vector<bool> bright(level.size());
    for (size_t i = 0; i < level.size(); ++i) bright[i] = level[i] >= sorted[cut];
    return bright;
}

// imageErrors over the pixels where mask == wanted (relMSE with the whole reference's ε).
ImageErrors regionErrors(const Image& a, const Image& reference, double epsilon, const std::vector<bool>& mask,
                         bool wanted) {
    double mse = 0.0, diff = 0.0, norm = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < a.pixelCount(); ++i) {
        if (mask[i] != wanted) continue;
        ++count;
        for (int c = 0; c < 3; ++c) {
            const double r = reference[i][c], d = double(a[i][c]) - r;
            mse += d * d / (r * r + epsilon);
            diff += d * d;
            norm += r * r;
        }
    }
    return {norm > 0.0 ? std::sqrt(diff / norm) : 0.0, count ? mse / (3.0 * double(count)) : 0.0};
}

// Errors of one run: all pixels, the bright region and the rest, for the last frame and the mean.
struct RunErrors {
    ImageErrors all[2], bright[2], dark[2];  // [0] last frame, [1] mean over frames
    double seconds = 0.0;
};

void accumulate(ImageErrors& sum, const ImageErrors& e, double weight) {
    sum.relMse += weight * e.relMse;
    sum.relL2 += weight * e.relL2;
}

RunErrors measure(DifferentiableScene& scene, ad::ParamIndex k, const Setting& s, const StudyOptions& study,
                  const Reference& reference, const std::vector<bool>& bright, bool derivative) {
    RunErrors mean;
    for (int seed = 1; seed <= study.seeds; ++seed) {
        const SequenceResult r = runSequence(scene, k, gradientOptions(s, study, study.spp, uint64_t(seed), derivative),
                                             derivative, study.frames, study.burnIn);
        const double w = 1.0 / study.seeds, eps = reference.mseEpsilon();
        const Image* images[2] = {&r.last, &r.mean};
        for (int m = 0; m < 2; ++m) {
            accumulate(mean.all[m], imageErrors(*images[m], reference), w);
            accumulate(mean.bright[m], regionErrors(*images[m], reference.image, eps, bright, true), w);
            accumulate(mean.dark[m], regionErrors(*images[m], reference.image, eps, bright, false), w);
        }
        mean.seconds += w * r.seconds / (r.frames + (s.method == Method::ReSTIR ? study.burnIn : 0));
    }
    return mean;
}

std::string cell(double v, double ris) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g (%.2f)", v, ris > 0.0 ? v / ris : 0.0);
    return text;
}

void studyQuantity(const StudyScene& s, const StudyOptions& study, bool derivative, Report& report) {
    auto scene = loadBenchScene(s.file, study.resolution, s.blocks);
    const ad::ParamIndex k = derivative ? scene->parameters().scalarIndex(s.parameter) : ad::ParamIndex{};
    const std::string quantity = derivative ? "d_" + s.parameter : "forward";
    const std::filesystem::path file =
        study.out / ("reference_" + s.name + "_" + quantity + "_" + std::to_string(study.resolution) + ".exr");
    const Reference reference = cachedReference(file, [&](uint64_t seed) {
        Setting pt{"pt", Method::PT};
        return runSequence(*scene, k, gradientOptions(pt, study, study.referenceSpp / 2, seed, derivative), derivative,
                           1, 0)
            .last;
    });
    const std::vector<bool> bright = brightMask(reference.image);
    std::string table = "## " + s.name + ", " + quantity + "\n\nReference PT " + std::to_string(study.referenceSpp) +
                        " spp (relL2 " + std::to_string(reference.relativeError) +
                        "). Cells: value (ratio to RIS). relMSE with ε = (0.1·mean|ref|)² of the whole image; bright = "
                        "the brightest 10 % of the reference's pixels.\n\n"
                        "| setting | s/frame | relMSE last | relMSE mean | relMSE bright | relMSE dark | relL2 last | "
                        "relL2 mean | relL2 bright | relL2 dark | mean/last relMSE |\n"
                        "|---|---|---|---|---|---|---|---|---|---|---|\n";
    RunErrors ris;
    for (const Setting& setting : settings()) {
        const RunErrors e = measure(*scene, k, setting, study, reference, bright, derivative);
        if (setting.method == Method::RIS) ris = e;
        char seconds[32], ratio[32];
        std::snprintf(seconds, sizeof seconds, "%.4f", e.seconds);
        std::snprintf(ratio, sizeof ratio, "%.3f", e.all[1].relMse / e.all[0].relMse);
        table += "| " + setting.name + " | " + seconds + " | " + cell(e.all[0].relMse, ris.all[0].relMse) + " | " +
                 cell(e.all[1].relMse, ris.all[1].relMse) + " | " + cell(e.bright[0].relMse, ris.bright[0].relMse) +
                 " | " + cell(e.dark[0].relMse, ris.dark[0].relMse) + " | " + cell(e.all[0].relL2, ris.all[0].relL2) +
                 " | " + cell(e.all[1].relL2, ris.all[1].relL2) + " | " + cell(e.bright[0].relL2, ris.bright[0].relL2) +
                 " | " + cell(e.dark[0].relL2, ris.dark[0].relL2) + " | " + ratio + " |\n";
        report.record({{"scene", s.name},
                       {"quantity", quantity},
                       {"setting", setting.name},
                       {"seconds_per_frame", e.seconds},
                       {"rel_mse_last", e.all[0].relMse},
                       {"rel_mse_mean", e.all[1].relMse},
                       {"rel_mse_bright", e.bright[0].relMse},
                       {"rel_mse_dark", e.dark[0].relMse},
                       {"rel_l2_last", e.all[0].relL2},
                       {"rel_l2_mean", e.all[1].relL2},
                       {"rel_l2_bright", e.bright[0].relL2},
                       {"rel_l2_dark", e.dark[0].relL2}});
        std::fprintf(stderr, "psdr-bench-reuse: %s %s %s done\n", s.name.c_str(), quantity.c_str(),
                     setting.name.c_str());
    }
    report.markdown += table + "\n";
}

}  // namespace
}  // namespace psdr::bench

int main(int argc, char** argv) {
    using namespace psdr::bench;
    StudyOptions study;
    bool forwardOnly = false;
    CLI::App app{"psdr-bench-reuse: ReSTIR reuse settings against RIS at equal spp, bright and dark regions"};
    app.add_option("--out", study.out, "Output directory (report.md, results.jsonl, cached references)");
    app.add_option("--resolution", study.resolution)->check(CLI::Range(8, 1024));
    app.add_option("--spp", study.spp)->check(CLI::Range(1, 1024));
    app.add_option("--candidates", study.candidates)->check(CLI::Range(1, 256));
    app.add_option("--frames", study.frames, "Frames measured after burn-in")->check(CLI::Range(1, 1000));
    app.add_option("--burn-in", study.burnIn, "ReSTIR frames before the measured ones")->check(CLI::Range(0, 1000));
    app.add_option("--seeds", study.seeds)->check(CLI::Range(1, 64));
    app.add_option("--reference-spp", study.referenceSpp)->check(CLI::Range(2, 1 << 20));
    app.add_option("--scenes", study.scenes, "many_lights, knot, key, tree, oxalis (default: all)");
    app.add_flag("--forward-only", forwardOnly, "Skip the derivative images");
    CLI11_PARSE(app, argc, argv);
    try {
        std::filesystem::create_directories(study.out);
        Report report;
        for (const StudyScene& s : studyScenes()) {
            if (!study.scenes.empty() &&
                std::find(study.scenes.begin(), study.scenes.end(), s.name) == study.scenes.end())
                continue;
            studyQuantity(s, study, false, report);
            if (!forwardOnly && !s.parameter.empty()) studyQuantity(s, study, true, report);
            psdr::writeTextFile(study.out / "report.md", "# Reuse study\n\n" + report.markdown);
            psdr::writeTextFile(study.out / "results.jsonl", report.jsonl);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psdr-bench-reuse: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
