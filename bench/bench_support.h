// Shared pieces of psdr-bench: the error measure, scene loading at the bench resolution, cached
// references with their own standard error, and the report (results.jsonl + report.md) the
// suites append to.
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <psdr/geometry/differentiable_scene.h>

namespace psdr::bench {

nlohmann::json readJson(const std::filesystem::path& file);  // throws psdr::Error when unreadable

// ‖a − reference‖₂ / ‖reference‖₂ over all pixels and channels (0 for a black reference).
double relativeError(const Image& a, const Image& reference);

// The per-pixel relative MSE of the ReSTIR literature: the mean over pixels and channels of
// (a − ref)² / (ref² + ε).
double relativeMse(const Image& a, const Image& reference, double epsilon);
// ε of relativeMse for a reference: (0.1 · mean |ref|)², so that the measure does not change when
// both images are scaled (a derivative image's units are arbitrary) and pixels far darker than
// the mean (black, or a zero derivative) do not dominate it.
double relativeMseEpsilon(const Image& reference);

// The two lighting regimes of a paper scene (issue 23, docs/bench-scenes.md): the scene's own
// lights, and the paper's, where distractor emitters take most of the light candidates.
enum class Lighting { Easy, Paper };
constexpr Lighting kLightings[] = {Lighting::Easy, Lighting::Paper};

// The bench.json field that names the scene file of a regime: "scene" or "paper_lighting".
const char* sceneField(Lighting lighting);
// "easy" or "paper", as the reports' records name the regime.
const char* lightingName(Lighting lighting);

// A scene with its first camera resized to resolution², differentiable in the named parameter
// blocks ("floor.albedo", "tree.rotate").
std::unique_ptr<DifferentiableScene> loadBenchScene(const std::filesystem::path& file, int resolution,
                                                    const std::vector<std::string>& blocks);

struct Reference {
    Image image;
    double relativeError = 0.0;  // estimated relative L2 error of the reference itself
    double relativeMse = 0.0;    // and its estimated relative MSE (with mseEpsilon())
    double mseEpsilon() const { return relativeMseEpsilon(image); }
};

// An estimate's errors against a reference.
struct ImageErrors {
    double relL2 = 0.0;   // relativeError
    double relMse = 0.0;  // relativeMse with the reference's ε
};
ImageErrors imageErrors(const Image& a, const Reference& reference);

// The mean of two independent halves half(seed), cached in `file` (EXR) with its errors in
// file + ".json": each half is as far from the mean as the mean is from the truth, in
// expectation, so the reference's errors are those of a half measured against the mean.
Reference cachedReference(const std::filesystem::path& file, const std::function<Image(uint64_t seed)>& half);

// How many units of work (samples per pixel, spp multipliers) fit in `budget` seconds when one
// unit takes `secondsPerUnit` (time linear in the units, as it is in spp); at least 1.
int unitsFitting(double budget, double secondsPerUnit);

// Whether the suite is to run: `only` lists the suites asked for, empty for all.
bool selected(const std::vector<std::string>& only, const std::string& suite);

struct Report {
    std::string jsonl;     // one JSON record per line
    std::string markdown;  // sections of report.md
    std::string summary;   // rows of report.md's summary table: suite | anchor | error ratios to the anchor
    void record(const nlohmann::json& r) { jsonl += r.dump() + "\n"; }
};

}  // namespace psdr::bench
