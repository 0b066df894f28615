// Write-then-rename: output appears under its final name only when complete, so an interrupted or
// failed write (a full disk included) never leaves a truncated file where the user expects a result.
#pragma once
#include <filesystem>
#include <string_view>

namespace psdr {

// Writes `bytes` (text or binary) to path atomically: a temporary file in the same directory,
// every write checked, fsync, then rename over the target. On failure the target is left as it
// was, the temporary file is removed and psdr::Error names the path.
void writeTextFile(const std::filesystem::path& path, std::string_view bytes);

}  // namespace psdr
