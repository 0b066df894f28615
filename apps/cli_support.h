// Small pieces the subcommands share: output-path checks before any work, and the --stats JSON.
#pragma once
#include <string>
#include <nlohmann/json.hpp>
#include <psdr/apps/commands.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/integrators/pipeline/frame_sequence.h>

namespace psdr::cli {

// Fails (one line) unless the directory exists and, for images, the extension is .exr/.png/.jpg.
void checkOutputPath(const std::string& path, const std::string& option, bool image);

// Checks -o, --mean-out and --stats, plus `extra` (option, path) outputs, and that no two of them
// name the same file (one would overwrite the other).
void checkOutputs(const CommonArgs& args, const std::vector<std::pair<std::string, std::string>>& extra = {});

// Prints "psdr-restir: warning: FILE: …" for each way rays would miss in the scene
// (precisionWarnings in geometry/ray_tracer.h).
void warnAboutPrecision(const Scene& scene, const std::string& file);

// Warnings for options that change nothing, one line each:
// "psdr-restir: warning: --candidates: does nothing with --method pt (…)".
void warnAboutIdleOptions(const CommonArgs& args);
void warnIdle(const std::string& option, const std::string& why);

// "psdr-restir: warning: FILE: …" when no emitter can light anything a camera of `cameras` sees
// (every emitter faces away from it), so the image shows no reflected light.
void warnAboutUnlitViews(const DifferentiableScene& scene, const std::vector<int>& cameras, const std::string& file);

// --resolution and -D as the loaders take them; a name given twice to -D is refused.
SceneLoadOptions sceneLoadOptions(const std::string& resolution, const std::vector<std::string>& defines);

RenderOptions renderOptions(const CommonArgs& args);
SequenceOptions sequenceOptions(const CommonArgs& args);

// The scene with the parameters `names` plus the animated one (if any) selected.
std::unique_ptr<DifferentiableScene> loadDifferentiableScene(const CommonArgs& args, std::vector<std::string> names);

// Writes the sequence's last frame to args.output and, with --mean-out, the mean of all frames.
void writeFrames(const CommonArgs& args, const SequenceResult& frames);

// The --stats object of the contract: seconds_load, seconds_render, seconds_per_frame, frames,
// spp, rays, peak_rss_mb, plus whatever `extra` adds.
void writeStats(const CommonArgs& args, double secondsLoad, const SequenceResult& frames,
                const nlohmann::json& extra = nlohmann::json::object());

}  // namespace psdr::cli
