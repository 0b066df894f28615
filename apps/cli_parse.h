// Option checks and parse-error reporting for the CLI11 command line, in the project's wording:
// every usage error is one line "psdr-restir: error: …" with exit status 1 (docs/cli.md).
#pragma once
#include <climits>
#include <cmath>
#include <string>
#include <vector>
#include <CLI/CLI.hpp>
#include <psdr/core/math.h>

namespace psdr::cli {

// A whole number in [lo, hi] ("--spp: must be in [1, 1048576] (got '0')", "expected a whole
// number (got '2.5')"); hi = INT_MAX reads "at least lo".
CLI::Validator wholeNumber(long long lo, long long hi = INT_MAX);
// A number finite as a float (NaN, infinities and |x| > 3.4e38 refused) in [lo, hi], or above lo
// when `aboveLo`.
CLI::Validator finiteNumber(double lo, double hi, bool aboveLo = false);
inline CLI::Validator positiveNumber() { return finiteNumber(0.0, HUGE_VAL, true); }
// One of `names`, with a suggestion for a near miss.
CLI::Validator oneOf(std::vector<std::string> names);
// 0 or 1, and nothing else (a switch such as --target-visibility; 2 is not "true").
CLI::Validator zeroOrOne();
// A whole number in [0, 2^64 - 1] (--seed; a negative seed is refused, not wrapped around).
CLI::Validator unsignedNumber();
// "WIDTHxHEIGHT", each in [1, kMaxFilmSide] (--resolution), and the size it gives.
CLI::Validator filmSize();
glm::ivec2 parseFilmSize(const std::string& text);
// "NAME=VALUE" with NAME of letters, digits and '_' (-D, a Mitsuba $name).
CLI::Validator definition();

// Prints the error of a failed parse as one line and returns the exit status: 0 for --help and
// --version, 1 for every usage error.
int reportParseError(CLI::App& app, const CLI::ParseError& error);

}  // namespace psdr::cli
