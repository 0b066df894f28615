// Small pieces the subcommands share: output-path checks before any work, and the --stats JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include "apps/commands.h"
#include "integrators/pipeline/frame_sequence.h"

namespace psdr::cli {

// Fails (one line) unless the directory exists and, for images, the extension is .exr/.png/.jpg.
void checkOutputPath(const std::string& path, const std::string& option, bool image);

// Checks -o, --mean-out and --stats, plus `extra` (option, path) outputs, and that no two of them
// name the same file (one would overwrite the other).
void checkOutputs(const CommonArgs& args, const std::vector<std::pair<std::string, std::string>>& extra = {});

// Prints "psdr-restir: warning: FILE: …" for each way rays would miss in the scene
// (precisionWarnings in geometry/ray_tracer.h).
void warnAboutPrecision(const Scene& scene, const std::string& file);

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
