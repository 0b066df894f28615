// The inverse-rendering comparisons of issue 8 (paper §8.2, Figs. 1, 11-14) in miniature: each
// data/scenes/paper/<scene>/optimize.json is run with ReSTIR as written, and with PT and RIS at
// the samples per pixel that make their runs take about as long (burn-in included, as in the
// paper), with the same optimiser, learning rate and iterations; the final parameter RMSE against
// the target scene is recorded over several seeds.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_support.h"

namespace psdr::bench {

struct InverseSettings {
    int resolution;         // film size of every view (square)
    double iterationScale;  // multiplies each config's iterations
    int seeds;
};

// The suite names, one per comparison: inverse_oxalis, inverse_painting, inverse_kitty,
// inverse_octagon, inverse_worldmap.
const std::vector<std::string>& inverseSuiteNames();

// Runs the comparisons named in `only` (all when empty).
void runInverseSuites(const InverseSettings& settings, const std::filesystem::path& dir, Report& report,
                      const std::vector<std::string>& only);

}  // namespace psdr::bench
