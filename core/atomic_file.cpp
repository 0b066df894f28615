#include <psdr/core/atomic_file.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <psdr/core/error.h>

namespace psdr {
namespace {

std::string systemError() { return std::strerror(errno); }

// Writes all of `bytes` to fd, retrying short writes; false with errno set on failure.
bool writeAll(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            return false;
        }
        bytes.remove_prefix(size_t(n));
    }
    return true;
}

}  // namespace

void writeTextFile(const std::filesystem::path& path, std::string_view bytes) {
    const std::string target = path.string();
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    if (!std::filesystem::is_directory(dir)) fail(target, "", "output directory does not exist");
    // Same directory (rename stays on one file system) and extension as the target.
    std::string name = ".";
    name += path.stem().string();
    name += ".tmp" + std::to_string(::getpid());
    name += path.extension().string();
    const std::filesystem::path temporary = dir / name;
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) fail(target, "", "cannot create file (" + systemError() + ")");
    const bool written = writeAll(fd, bytes) && ::fsync(fd) == 0;
    const std::string problem = written ? "" : systemError();
    const bool closed = ::close(fd) == 0;
    if (!written || !closed) {
        const std::string why = written ? systemError() : problem;
        ::unlink(temporary.c_str());
        fail(target, "", "cannot write file (" + why + ")");
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const std::string why = systemError();
        ::unlink(temporary.c_str());
        fail(target, "", "cannot move finished file into place (" + why + ")");
    }
    // The rename itself reaches the disk with the directory's own fsync.
    const int dirFd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dirFd >= 0) {
        ::fsync(dirFd);
        ::close(dirFd);
    }
}

}  // namespace psdr
