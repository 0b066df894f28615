// The equal-time suites of psdr-bench on the paper-analogue scenes (data/scenes/paper): an image
// estimator (a forward render or a derivative image dI/dθ) per variant, run at a ladder of sample
// counts and compared with an anchor variant by relative error at a common time. The suites are
// the forward image (equal_time), Fig. 9 (secondary boundary of a tree's shadow: PT, RIS,
// ReSTIR), the Fig. 7 ablation (ReSTIR on some terms only, Eq. 27 edge guide), Fig. 8 (antithetic
// sampling, shared Q*) and each derivative component alone.
#pragma once
#include <filesystem>
#include <vector>

#include "bench/bench_support.h"

namespace psdr::bench {

struct SuiteSettings {
    int resolution, frames, burnIn, seeds;
    int referenceScale;                    // multiplies each suite's reference spp
    std::vector<int> anchorLadder;         // spp multipliers of the anchor variant's base spp
    std::vector<double> matchedFractions;  // the other variants' ladders: these fractions of the common time
};

// Runs the suites named in `only` (all when empty): forward_<knot|key|tree|oxalis> ("equal_time"
// selects all four), fig9_tree, fig7_knot, fig8_pig, and the per-component suites
// components_<knot|key|tree>_<interior|primary|pixel|secondary> and components_oxalis_interior
// ("components" selects all of them).
void runImageSuites(const SuiteSettings& settings, const std::filesystem::path& dir, Report& report,
                    const std::vector<std::string>& only);

// Every name runImageSuites accepts in `only`.
std::vector<std::string> imageSuiteNames();

}  // namespace psdr::bench
