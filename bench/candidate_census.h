// How often the RIS candidate generator (the light sampler's p_c) draws a light vertex that
// matters at the shading point: the paper's scenes are chosen so that most candidates land on
// lights that are hidden or contribute little (issue 23). A counting pass beside the renderer.
#pragma once
#include <cstdint>
#include <filesystem>

#include "bench/bench_support.h"

namespace psdr::bench {

struct CandidateCensus {
    uint64_t drawn = 0;         // candidates drawn at shading points with a material
    uint64_t contributing = 0;  // of those: non-zero unshadowed contribution L_e·f_s·G
    uint64_t visible = 0;       // of those: also unoccluded (what the RIS target p̂ keeps)
    double contributingFraction() const { return drawn ? double(contributing) / double(drawn) : 0.0; }
    double visibleFraction() const { return drawn ? double(visible) / double(drawn) : 0.0; }
};

// `perPixel` candidates from p_c at the surface seen through every pixel centre of the scene's
// first camera.
CandidateCensus countCandidates(const DifferentiableScene& scene, int perPixel, uint64_t seed);

// The census of every scene folder under `paperScenes` that has a bench.json, at resolution²
// pixels: one "candidate_census" record per scene file its bench.json names (the scene and its
// paper-lighting variant) and a report.md section.
void reportCandidateCensus(const std::filesystem::path& paperScenes, int resolution, Report& report);

}  // namespace psdr::bench
