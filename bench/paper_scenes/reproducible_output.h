// Writing generated text files so that running a generator twice gives byte-identical files:
// fixed number formatting, a fixed JSON layout, '\n' line ends, no timestamps.
#pragma once
#include <filesystem>
#include <string>
#include <nlohmann/json.hpp>
#include <psdr/core/atomic_file.h>  // writeTextFile, for the generators

namespace psdr::paper_scenes {

using Json = nlohmann::ordered_json;  // keeps fields in the order a generator adds them

// Six significant digits, "0" for magnitudes below 5e-7 (no "-0" or 1e-17 noise).
std::string formatNumber(double value);

// JSON with a compact, readable layout: a value stays on one line when it fits in ~100 columns,
// otherwise its members go one per line.
std::string layoutJson(const Json& value);

}  // namespace psdr::paper_scenes
