// psdr-restir optimize: inverse rendering of textures, emitter radiance and shapes from target
// images by the loop of apps/optimize (every term the parameters need), with the report,
// checkpoints every K iterations and on SIGINT/SIGTERM (exit status 130), --resume, and an
// exclusive lock on OUTDIR.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <psdr/apps/cli_support.h>
#include <psdr/apps/commands.h>
#include <psdr/apps/optimize/checkpoint.h>
#include <psdr/apps/optimize/optimize_report.h>
#include <psdr/core/error.h>
#include <psdr/core/parallel.h>
#include <psdr/core/progress.h>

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

// What a run writes into OUTDIR (docs/optimize.md, Outputs). --overwrite removes these and the
// temporary files of an interrupted write; targets/ is a cache checked by its key, and kept.
constexpr const char* kRunOutputs[] = {"loss.csv", "loss.svg",  "snapshots",  "params.json",     "parameters.csv",
                                       "plots",    "reference", "index.html", "checkpoint.cbor", "config.json"};
constexpr const char* kLockFile = ".lock";
constexpr const char* kTargetCache = "targets";

bool isRunOutput(const std::string& name) {
    for (const char* output : kRunOutputs)
        if (name == output) return true;
    return name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos;  // AtomicFile's names
}

// OUTDIR, created if missing and locked (flock on OUTDIR/.lock) until the run ends, so that a
// second run into it fails at once instead of mixing its files with this one's. The kernel drops
// the lock when the process ends, however it ends.
class LockedOutputDirectory {
public:
    LockedOutputDirectory(const std::filesystem::path& dir, const std::string& option) {
        std::error_code error;
        created_ = std::filesystem::create_directory(dir, error);
        if (error) fail(dir.string(), option, "cannot create the directory (" + error.message() + ")");
        dir_ = dir;
        const std::filesystem::path lock = dir / kLockFile;
        fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd_ < 0) fail(lock.string(), "", std::string("cannot create the lock file (") + std::strerror(errno) + ")");
        if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
            fail(dir.string(), option,
                 errno == EWOULDBLOCK
                     ? "another psdr-restir optimize is writing to this directory (it holds " + lock.string() + ")"
                     : std::string("cannot lock ") + lock.string() + " (" + std::strerror(errno) + ")");
    }
    ~LockedOutputDirectory() { ::close(fd_); }
    LockedOutputDirectory(const LockedOutputDirectory&) = delete;
    LockedOutputDirectory& operator=(const LockedOutputDirectory&) = delete;

    // What the directory holds apart from the lock.
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& entry : std::filesystem::directory_iterator(dir_))
            if (entry.path().filename() != kLockFile) names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    // Removes the directory again when this run created it and wrote nothing into it.
    void discardIfUnused() {
        if (!created_ || !entries().empty()) return;
        std::error_code ignored;
        std::filesystem::remove(dir_ / kLockFile, ignored);
        std::filesystem::remove(dir_, ignored);
    }

private:
    std::filesystem::path dir_;
    bool created_ = false;
    int fd_ = -1;
};

// A directory that holds files must be a run's to continue (--resume) or replace (--overwrite):
// a new run never mixes its files with another's, and --overwrite never deletes what a run did
// not write.
void prepareOutputDirectory(const OptimizeArgs& args, const LockedOutputDirectory& dir) {
    const std::vector<std::string> entries = dir.entries();
    if (entries.empty() || args.resume) return;
    if (!args.overwrite)
        fail(args.output, "-o",
             "is not empty (it holds '" + entries.front() +
                 "'); continue that run with --resume or replace its outputs with --overwrite");
    for (const std::string& name : entries)
        if (name != kTargetCache && !isRunOutput(name))
            fail(args.output, "--overwrite",
                 "holds '" + name +
                     "', which psdr-restir optimize does not write; "
                     "--overwrite removes only a previous run's outputs (choose another directory)");
    for (const std::string& name : entries)
        if (name != kTargetCache) std::filesystem::remove_all(std::filesystem::path(args.output) / name);
}

// --resolution and -D in place of (and beside) the config's "resolution" and "defines". The echoed
// config takes them too, so that the report shows them and --resume needs them again.
void applySceneOptions(const OptimizeArgs& args, OptimizationConfig& config) {
    const SceneLoadOptions options = sceneLoadOptions(args.resolution, args.defines);
    nlohmann::json json = nlohmann::json::parse(config.json);
    if (options.resolution) {
        config.resolution = options.resolution;
        json["resolution"] = {options.resolution->x, options.resolution->y};
    }
    for (const auto& [name, value] : options.defines) {
        config.defines[name] = value;
        json["defines"][name] = value;
    }
    config.json = json.dump();
}

}  // namespace

int runOptimize(const OptimizeArgs& args) {
    const std::filesystem::path outdir = args.output;
    const std::filesystem::path parent = outdir.has_parent_path() ? outdir.parent_path() : ".";
    if (std::filesystem::exists(outdir) && !std::filesystem::is_directory(outdir))
        fail(args.output, "-o", "exists and is not a directory");
    if (!std::filesystem::is_directory(parent)) fail(args.output, "-o", "parent directory does not exist");
    if (args.resume && args.overwrite) fail("", "--overwrite", "give --resume or --overwrite, not both");
    const std::filesystem::path checkpointFile = outdir / "checkpoint.cbor";
    const ThreadLimit threads(args.threads);

    OptimizationConfig config = readOptimizationConfig(args.config);
    applySceneOptions(args, config);
    std::error_code error;
    const std::filesystem::path configDir = config.file.has_parent_path() ? config.file.parent_path() : ".";
    if (std::filesystem::equivalent(outdir, configDir, error))
        fail(args.output, "-o",
             "is the config's own directory; the run would write its config.json and outputs among the "
             "inputs (choose another directory)");
    LockedOutputDirectory lock(outdir, "-o");
    std::optional<OptimizationLoop> started;
    std::optional<Checkpoint> saved;
    try {
        prepareOutputDirectory(args, lock);
        if (args.resume) saved = readCheckpoint(checkpointFile);
        started.emplace(std::move(config), outdir);
    } catch (const Error&) {
        lock.discardIfUnused();
        throw;
    }
    OptimizationLoop& loop = *started;
    warnAboutPrecision(loop.scene().scene(), loop.config().scene.string());
    std::vector<int> views(loop.scene().scene().cameras.size());
    for (size_t v = 0; v < views.size(); ++v) views[v] = int(v);
    warnAboutUnlitViews(loop.scene(), views, loop.config().scene.string());
    for (const std::string& note : loop.notes()) std::fprintf(stderr, "psdr-restir: note: %s\n", note.c_str());
    if (saved) loop.restore(*saved);
    const OptimizationConfig& c = loop.config();

    OptimizationReport report(outdir, loop);
    const bool terminal = ::isatty(STDERR_FILENO) != 0;
    const StopOnSignal stop;
    bool ranAny = false;
    if (loop.iteration() == 0) report.snapshot();  // the start, for the report's slider
    ProgressLog progress("optimize", size_t(std::max(c.iterations - loop.iteration(), 1)), "iteration", 1, true);
    while (!loop.finished()) {
        const double before = loop.history().empty() ? 0.0 : loop.history().back().seconds;
        const IterationRecord r = loop.step();
        ranAny = true;
        report.writeLossFiles();
        const int done = loop.iteration();
        progress.unitDone();
        if (terminal)
            std::fprintf(
                stderr, "\rpsdr-restir optimize: iteration %d/%d  loss %.4g  %.3f s/iteration  ends about %s   ", done,
                c.iterations, r.loss, r.seconds - before, ProgressLog::finishClock(progress.secondsLeft()).c_str());
        if (done % c.snapshotEvery == 0 || loop.finished()) report.snapshot();
        const bool interrupted = stop.requested() && !loop.finished();
        if ((c.checkpointEvery > 0 && done % c.checkpointEvery == 0) || loop.finished() || interrupted)
            writeCheckpoint(loop.checkpoint(), checkpointFile);
        if (interrupted) {
            report.writeIndex(false);
            std::fprintf(
                stderr,
                "%spsdr-restir optimize: interrupted after iteration %d; checkpoint %s (continue with --resume)\n",
                terminal ? "\n" : "", done, checkpointFile.string().c_str());
            return kInterruptedStatus;
        }
    }
    if (!ranAny) report.snapshot();  // resumed a finished run: refresh the report
    if (terminal && ranAny) std::fputc('\n', stderr);
    const IterationRecord& last = loop.history().back();
    std::string summary = "loss " + std::to_string(last.loss);
    if (const auto error = loop.parameterError()) summary += ", parameter RMSE " + std::to_string(*error);
    if (loop.skippedGradients() > 0)
        summary += ", " + std::to_string(loop.skippedGradients()) + " non-finite gradient entries skipped";
    std::fprintf(stderr, "psdr-restir optimize: %d iterations in %.2f s (%s); report: %s\n", loop.iteration(),
                 last.seconds, summary.c_str(), (outdir / "index.html").string().c_str());
    return 0;
}

}  // namespace psdr::cli
