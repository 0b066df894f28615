// The derivative benchmarks of issues 6, 7 and 9 on the paper-analogue scenes (data/scenes/paper):
// Fig. 9 (secondary boundary of a tree's shadow: PT, RIS, ReSTIR), the Fig. 7 ablation (ReSTIR on
// some terms only, Eq. 27 edge guide) and Fig. 8 (antithetic sampling, shared Q*), each as relative
// error of the derivative image dI/dθ at equal time.
#pragma once
#include <filesystem>
#include <vector>

#include "bench/bench_support.h"

namespace psdr::bench {

struct GradientSettings {
    int resolution, frames, burnIn, seeds;
    int referenceScale;       // multiplies each suite's reference spp
    std::vector<int> anchorLadder;          // spp multipliers of the anchor variant's base spp
    std::vector<double> matchedFractions;   // the other variants' ladders: these fractions of the common time
};

// Runs the suites named in `only` (all when empty): fig9_tree, fig7_knot, fig8_pig, and the
// per-component suites components_<knot|key|tree>_<interior|primary|pixel|secondary> and
// components_oxalis_interior ("components" selects all of them).
void runGradientSuites(const GradientSettings& settings, const std::filesystem::path& dir, Report& report,
                       const std::vector<std::string>& only);

// Every name runGradientSuites accepts in `only`.
std::vector<std::string> gradientSuiteNames();

}  // namespace psdr::bench
