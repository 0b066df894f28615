// What `psdr-restir optimize` leaves in OUTDIR for people to look at (docs/optimize.md, Outputs):
// loss.csv, a loss plot (loss.svg), snapshots of the views (rendered | target | |difference|) and of
// the parameters, params.json, and index.html tying them together with the config. Every file is
// written atomically, so a reader never sees half a file.
#pragma once
#include <filesystem>
#include "integrators/optimize/optimization_loop.h"

namespace psdr::cli {

class OptimizationReport {
public:
    // Creates OUTDIR and writes what does not change during the run (the config, the references).
    OptimizationReport(std::filesystem::path outdir, const OptimizationLoop& loop);

    // loss.csv and loss.svg from the loop's history (cheap: done after every iteration).
    void writeLossFiles() const;
    // A snapshot of the current state under snapshots/NNNNNN/, params.json and index.html.
    void snapshot();
    // index.html; `running` adds an automatic reload so an open page follows the run.
    void writeIndex(bool running) const;

private:
    std::filesystem::path outdir_;
    const OptimizationLoop& loop_;
    std::string latest_;  // the latest snapshot directory, relative to OUTDIR
};

// The loss plot: log10 of the loss (and of the parameter error, when known) against iteration.
std::string lossPlotSvg(const std::vector<IterationRecord>& history);

}  // namespace psdr::cli
