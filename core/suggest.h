// "Did you mean" for names the user mistyped: option, command, shape, material and parameter
// names are all checked against the names that exist.
#pragma once
#include <string>
#include <vector>

namespace psdr {

// The candidate closest to `given` by edit distance when it is close enough to be a typo (at most
// a third of its length, and at least 1), else empty.
std::string closestName(const std::string& given, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" for closestName, or "".
std::string didYouMean(const std::string& given, const std::vector<std::string>& candidates);

// "a, b, c" ("a, b, … (N in all)" beyond `limit` names).
std::string nameList(const std::vector<std::string>& names, size_t limit = 12);

}  // namespace psdr
