// Every file the program reads goes through these checks: it must be a regular file (a FIFO or a
// device such as /dev/zero would block or never end) and at most a size limit, and each refusal
// is one line naming the file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace psdr {

constexpr uint64_t kMaxInputBytes = uint64_t(2) << 30;  // 2 GiB

// For readers that open the file themselves (OpenImageIO, OpenMesh): fails with "path: problem"
// unless path names a regular file of at most `limit` bytes.
void checkInputFile(const std::filesystem::path& path, uint64_t limit = kMaxInputBytes);

// Whether `path` names anything. Never throws: a name that cannot be looked up (too long, a
// component that is not a directory) does not exist, so that callers refuse it with their own
// one-line error.
bool fileExists(const std::filesystem::path& path);

// The whole file, checked as above on the opened file (opening does not wait on a FIFO).
std::string readInputFile(const std::filesystem::path& path, uint64_t limit = kMaxInputBytes);

}  // namespace psdr
