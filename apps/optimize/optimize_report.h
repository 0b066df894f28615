// What `psdr-restir optimize` leaves in OUTDIR for people to look at (docs/optimize.md, Outputs):
// loss.csv, a loss plot (loss.svg), parameters.csv with the value and the error of every parameter
// over the iterations and their plots (plots/), snapshots of the views (rendered | target |
// |difference|) and of the parameters, params.json, and index.html tying them together with a
// snapshot slider and the config. Every file is written atomically, so a reader never sees half a
// file.
#pragma once
#include <filesystem>
#include <psdr/apps/optimize/optimization_loop.h>

namespace psdr::cli {

class OptimizationReport {
public:
    // Creates OUTDIR and writes what does not change during the run (the config, the references).
    // A resumed run keeps the rows of an existing parameters.csv before its iteration.
    OptimizationReport(std::filesystem::path outdir, const OptimizationLoop& loop);

    // loss.csv, loss.svg and a parameters.csv row for the parameters after the latest update
    // (cheap: done after every iteration).
    void writeLossFiles();
    // A snapshot of the current state under snapshots/NNNNNN/, params.json, the parameter plots
    // and index.html.
    void snapshot();
    // index.html; `running` adds an automatic reload so an open page follows the run.
    void writeIndex(bool running) const;

private:
    // A parameter the report follows: plotted values (translate, rotate, scale, radiance, a constant
    // albedo; not meshes or textures, which the snapshots show) and its reference, when known.
    struct Tracked {
        size_t parameter;  // index into the scene's parameters
        bool plotted;
        std::vector<float> reference;  // flat like the values; empty when unknown
    };
    // One row of parameters.csv: the state at the start of an iteration.
    struct Row {
        int iteration;
        std::vector<double> values;  // the plotted parameters' scalars, in order
        std::vector<double> errors;  // the RMSE of each parameter with a reference, in order
    };
    std::string parameterHeader() const;
    Row currentRow() const;
    void readRows();  // the rows of a previous run's parameters.csv before the current iteration
    void writeParameterFiles() const;
    void writePlots() const;

    std::filesystem::path outdir_;
    const OptimizationLoop& loop_;
    std::string latest_;  // the latest snapshot directory, relative to OUTDIR
    std::vector<Tracked> tracked_;
    std::vector<Row> rows_;
};

// The loss plot: log10 of the loss (and of the parameter error, when known) against iteration.
std::string lossPlotSvg(const std::vector<IterationRecord>& history);

}  // namespace psdr::cli
