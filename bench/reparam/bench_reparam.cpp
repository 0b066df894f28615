// Reparameterised visibility derivatives (--boundary reparam) against edge sampling at equal time:
// dI/dθ of a floor's image for the translation of an occluder seen only through its shadow. The
// simple scene's occluder is a square (4 edges); the complex one is a sphere of 327 680 triangles
// (many shadow silhouettes). Each method runs independent seeds until its time budget is spent.
// The reference is central differences of forward renders with common random numbers (its own
// noise is printed): unlike an edge-sampling reference it does not get noisier with the number of
// silhouette edges, so reparam's bias can be measured on the sphere too.
// Reported per method: seconds per run, the relative bias Σ|mean − ref| / Σ|ref| (with the part
// noise alone explains) and the error of one budget's worth of runs, RMS over pixels relative to
// the reference's RMS. Usage: psdr-bench-reparam OUTDIR [budget seconds = 20].
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include <psdr/core/io/scene_loader.h>
#include <psdr/core/progress.h>
#include <psdr/integrators/pipeline/central_difference.h>
#include <psdr/integrators/pipeline/frame_sequence.h>

namespace {

using namespace psdr;
using nlohmann::json;

// data/scenes/shadow/shadow.json: a floor, a square light, a square occluder and a camera under
// the occluder that sees only the floor and the shadow.
json shadowSceneFile() {
    return json::parse(std::ifstream(std::filesystem::path(PSDR_SOURCE_DIR) / "data/scenes/shadow/shadow.json"));
}

// The shadow scene with `occluder` in place of its own.
json shadowScene(const json& occluder) {
    json scene = shadowSceneFile();
    for (json& shape : scene["shapes"])
        if (shape["name"] == "occluder") shape = occluder;
    return scene;
}

struct Estimate {
    std::vector<double> sum, sum2;
    int runs = 0;
    double seconds = 0.0;
};

// Runs `image(seed)` for seeds from seed0 until `budget` seconds (at least 2 runs).
template <class ImageOfSeed>
Estimate runFor(double budget, uint64_t seed0, ImageOfSeed&& imageOf) {
    Estimate e;
    const Timer timer;
    while (e.runs < 2 || timer.seconds() < budget) {
        const Image image = imageOf(seed0 + uint64_t(e.runs));
        if (e.sum.empty()) e.sum.assign(image.pixelCount(), 0.0), e.sum2.assign(image.pixelCount(), 0.0);
        for (size_t i = 0; i < image.pixelCount(); ++i) {
            const double v = image[i].x;
            e.sum[i] += v, e.sum2[i] += v * v;
        }
        ++e.runs;
    }
    e.seconds = timer.seconds();
    return e;
}

Image derivativeImage(DifferentiableScene& scene, ad::ParamIndex k, GradientOptions o, uint64_t seed) {
    o.seed = seed;
    o.showProgress = false;
    return o.method == Method::ReSTIR ? derivativeSequence(scene, k, o, SequenceOptions{2, 2, std::nullopt}).mean
                                      : GradientRenderer(scene).derivativeImage(k, o).image;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: psdr-bench-reparam OUTDIR [budget seconds]\n");
        return 1;
    }
    const std::filesystem::path out = argv[1];
    const double budget = argc > 2 ? std::atof(argv[2]) : 20.0;
    std::filesystem::create_directories(out);
    const json square = shadowSceneFile()["shapes"][1];
    const json sphere = {
        {"name", "occluder"},  {"type", "sphere"},
        {"radius", 0.15},      {"subdivisions", 7},
        {"material", "black"}, {"transform", {{"translate", {0.05, -0.02, 0.75}}}}};  // above the camera
    std::ofstream results(out / "results.jsonl");
    std::printf(
        "| scene | method | visibility | s/run | runs | bias (noise part) | error at equal time "
        "|\n|---|---|---|---|---|---|---|\n");
    for (const auto& [name, occluder] :
         {std::pair{"square (4 edges)", square}, std::pair{"sphere (327680 triangles)", sphere}}) {
        const std::filesystem::path file = out / (std::string(name).substr(0, 6) + ".json");
        std::ofstream(file) << shadowScene(occluder).dump();
        DifferentiableScene scene(loadScene(file), {"occluder.translate"});
        const ad::ParamIndex k = scene.parameters().scalarIndex("occluder.translate.x");
        // h = 0.01 moves the shadow's edge by ~0.01 on the floor, a third of a pixel: the central
        // difference's own bias (∝ h² ∂³I) is below its noise.
        constexpr int kReferenceSpp = 1024;
        const Estimate ref = runFor(4.0 * budget, 1000, [&](uint64_t seed) {
            RenderOptions o;
            o.method = Method::PT;
            o.spp = kReferenceSpp;
            o.seed = seed;
            o.showProgress = false;
            return centralDifference(scene, k, o, 0.01).image;
        });
        const size_t n = ref.sum.size();
        std::vector<double> refMean(n);
        double refAbs = 0.0, refSquares = 0.0, refNoise = 0.0;
        for (size_t i = 0; i < n; ++i) {
            refMean[i] = ref.sum[i] / ref.runs;
            refAbs += std::abs(refMean[i]);
            refSquares += refMean[i] * refMean[i];
            refNoise += std::sqrt(std::max(0.0, ref.sum2[i] / ref.runs - refMean[i] * refMean[i]) / ref.runs);
        }
        std::printf("| %s | reference: central differences, PT %d spp, %d runs | | | | noise %.3f | |\n", name,
                    kReferenceSpp, ref.runs, refNoise / refAbs);
        for (const Method method : {Method::PT, Method::ReSTIR})
            for (const VisibilityMethod visibility : {VisibilityMethod::Edge, VisibilityMethod::Reparam}) {
                GradientOptions o;
                o.method = method;
                o.spp = 4;
                o.ris.candidates = 4;
                o.terms = GradientTerms::all();
                o.visibility = visibility;
                const Estimate e = runFor(budget, 1, [&](uint64_t seed) { return derivativeImage(scene, k, o, seed); });
                const double perRun = e.seconds / e.runs;
                double bias = 0.0, noise = 0.0, variance = 0.0;
                for (size_t i = 0; i < n; ++i) {
                    const double mean = e.sum[i] / e.runs, var = std::max(0.0, e.sum2[i] / e.runs - mean * mean);
                    bias += std::abs(mean - refMean[i]);
                    noise += std::sqrt(2.0 / M_PI * var / e.runs);
                    variance += var;
                }
                // One budget's worth of runs: variance / (budget / perRun), plus the squared bias.
                double biasSquares = 0.0;
                for (size_t i = 0; i < n; ++i) biasSquares += std::pow(e.sum[i] / e.runs - refMean[i], 2);
                const double equalTime = std::sqrt((variance * perRun / budget + biasSquares) / refSquares);
                const char* vis = visibility == VisibilityMethod::Edge ? "edge" : "reparam";
                std::printf("| %s | %s | %s | %.3f | %d | %.3f (%.3f) | %.3f |\n", name, methodName(method).c_str(),
                            vis, perRun, e.runs, bias / refAbs, noise / refAbs, equalTime);
                std::fflush(stdout);
                results << json{{"scene", name},
                                {"method", methodName(method)},
                                {"visibility", vis},
                                {"seconds_per_run", perRun},
                                {"runs", e.runs},
                                {"relative_bias", bias / refAbs},
                                {"bias_noise_part", noise / refAbs},
                                {"relative_error_equal_time", equalTime},
                                {"budget_s", budget}}
                               .dump()
                        << "\n";
            }
    }
    return 0;
}
