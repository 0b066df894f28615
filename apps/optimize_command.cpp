// psdr-restir optimize: inverse rendering of textures and emitter radiance from target images by
// the loop of integrators/optimize (interior term), with the report, checkpoints every K
// iterations and on SIGINT/SIGTERM (exit status 130), and --resume.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include "apps/commands.h"
#include "apps/optimize_report.h"
#include "core/error.h"
#include "core/parallel.h"
#include "integrators/optimize/checkpoint.h"

namespace psdr::cli {
namespace {

volatile std::sig_atomic_t gStopRequested = 0;
extern "C" void requestStop(int) { gStopRequested = 1; }

// Installs the SIGINT/SIGTERM handlers while alive: the loop finishes its iteration, writes a
// checkpoint and exits, instead of dying mid-iteration with nothing to resume from.
class StopOnSignal {
public:
    StopOnSignal() {
        gStopRequested = 0;
        previousInt_ = std::signal(SIGINT, requestStop);
        previousTerm_ = std::signal(SIGTERM, requestStop);
    }
    ~StopOnSignal() {
        std::signal(SIGINT, previousInt_);
        std::signal(SIGTERM, previousTerm_);
    }
    bool requested() const { return gStopRequested != 0; }

private:
    void (*previousInt_)(int);
    void (*previousTerm_)(int);
};

constexpr int kInterruptedStatus = 130;

}  // namespace

int runOptimize(const OptimizeArgs& args) {
    const std::filesystem::path outdir = args.output;
    const std::filesystem::path parent = outdir.has_parent_path() ? outdir.parent_path() : ".";
    if (std::filesystem::exists(outdir) && !std::filesystem::is_directory(outdir))
        fail(args.output, "-o", "exists and is not a directory");
    if (!std::filesystem::is_directory(parent)) fail(args.output, "-o", "parent directory does not exist");
    const std::filesystem::path checkpointFile = outdir / "checkpoint.cbor";
    const ThreadLimit threads(args.threads);

    OptimizationConfig config = readOptimizationConfig(args.config);
    std::optional<Checkpoint> saved;
    if (args.resume) saved = readCheckpoint(checkpointFile);
    OptimizationLoop loop(std::move(config), outdir);
    for (const std::string& note : loop.notes()) std::fprintf(stderr, "psdr-restir: note: %s\n", note.c_str());
    if (saved) loop.restore(*saved);
    const OptimizationConfig& c = loop.config();

    OptimizationReport report(outdir, loop);
    const bool terminal = ::isatty(STDERR_FILENO) != 0;
    const StopOnSignal stop;
    bool ranAny = false;
    while (!loop.finished()) {
        const double before = loop.history().empty() ? 0.0 : loop.history().back().seconds;
        const IterationRecord r = loop.step();
        ranAny = true;
        report.writeLossFiles();
        const int done = loop.iteration();
        if (terminal)
            std::fprintf(stderr, "\rpsdr-restir optimize: iteration %d/%d  loss %.4g  %.3f s/iteration   ", done, c.iterations,
                         r.loss, r.seconds - before);
        if (done % c.snapshotEvery == 0 || loop.finished()) report.snapshot();
        const bool interrupted = stop.requested() && !loop.finished();
        if ((c.checkpointEvery > 0 && done % c.checkpointEvery == 0) || loop.finished() || interrupted)
            writeCheckpoint(loop.checkpoint(), checkpointFile);
        if (interrupted) {
            report.writeIndex(false);
            std::fprintf(stderr, "%spsdr-restir optimize: interrupted after iteration %d; checkpoint %s (continue with --resume)\n",
                         terminal ? "\n" : "", done, checkpointFile.string().c_str());
            return kInterruptedStatus;
        }
    }
    if (!ranAny) report.snapshot();  // resumed a finished run: refresh the report
    if (terminal && ranAny) std::fputc('\n', stderr);
    const IterationRecord& last = loop.history().back();
    std::string summary = "loss " + std::to_string(last.loss);
    if (const auto error = loop.parameterError()) summary += ", parameter RMSE " + std::to_string(*error);
    if (loop.skippedGradients() > 0) summary += ", " + std::to_string(loop.skippedGradients()) + " non-finite gradient entries skipped";
    std::fprintf(stderr, "psdr-restir optimize: %d iterations in %.2f s (%s); report: %s\n", loop.iteration(), last.seconds,
                 summary.c_str(), (outdir / "index.html").string().c_str());
    return 0;
}

}  // namespace psdr::cli
