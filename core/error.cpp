#include <psdr/core/error.h>

namespace psdr {

void fail(const std::string& file, const std::string& field, const std::string& problem) {
    std::string message;
    if (!file.empty()) message += file + ": ";
    if (!field.empty()) message += field + ": ";
    message += problem;
    throw Error(message);
}

}  // namespace psdr
