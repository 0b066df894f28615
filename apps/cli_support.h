// Small pieces the subcommands share: output-path checks before any work, and the --stats JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include "apps/commands.h"
#include "integrators/forward/forward_renderer.h"

namespace psdr::cli {

// Fails (one line) unless the directory exists and, for images, the extension is .exr/.png/.jpg.
void checkOutputPath(const std::string& path, const std::string& option, bool image);

RenderOptions renderOptions(const CommonArgs& args);

// The --stats object of the contract: seconds_load, seconds_render, seconds_per_frame, frames,
// spp, rays, peak_rss_mb, plus whatever `extra` adds.
void writeStats(const CommonArgs& args, double secondsLoad, double secondsRender, uint64_t rays, int width,
                int height, const nlohmann::json& extra = nlohmann::json::object());

}  // namespace psdr::cli
