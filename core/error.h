// Errors the user can act on: every message names the file, the field and the problem in one line.
#pragma once
#include <stdexcept>
#include <string>

namespace psdr {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "file: field: problem" (parts that are empty are left out).
[[noreturn]] void fail(const std::string& file, const std::string& field, const std::string& problem);

}  // namespace psdr
