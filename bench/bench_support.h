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

// A scene with its first camera resized to resolution², differentiable in the named parameter
// blocks ("floor.albedo", "tree.rotate").
std::unique_ptr<DifferentiableScene> loadBenchScene(const std::filesystem::path& file, int resolution,
                                                    const std::vector<std::string>& blocks);

struct Reference {
    Image image;
    double relativeError = 0.0;  // estimated relative L2 error of the reference itself
};

// The mean of two independent halves half(seed), cached in `file` (EXR) with its relative error
// in file + ".json": half the relative difference of the halves (which differ by twice the
// mean's error, in expectation).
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
