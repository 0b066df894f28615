#include <psdr/core/input_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <psdr/core/error.h>

namespace psdr {
namespace {

[[noreturn]] void failOpening(const std::string& name) {
    fail(name, "",
         errno == ENOENT ? std::string("file not found")
                         : "cannot read file (" + std::string(std::strerror(errno)) + ")");
}

std::string sizeText(uint64_t bytes) {
    if (bytes % (uint64_t(1) << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
    if (bytes % (uint64_t(1) << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
    return std::to_string(bytes) + " bytes";
}

void checkStatus(const struct stat& status, const std::string& name, uint64_t limit) {
    if (!S_ISREG(status.st_mode)) {
        const char* kind = S_ISFIFO(status.st_mode)   ? "a FIFO"
                           : S_ISCHR(status.st_mode)  ? "a character device"
                           : S_ISBLK(status.st_mode)  ? "a block device"
                           : S_ISDIR(status.st_mode)  ? "a directory"
                           : S_ISSOCK(status.st_mode) ? "a socket"
                                                      : "a special file";
        fail(name, "", std::string("not a regular file (") + kind + ")");
    }
    if (uint64_t(status.st_size) > limit) fail(name, "", "file is larger than " + sizeText(limit));
}

}  // namespace

bool fileExists(const std::filesystem::path& path) {
    std::error_code error;
    return std::filesystem::exists(path, error);
}

void checkInputFile(const std::filesystem::path& path, uint64_t limit) {
    struct stat status;
    if (::stat(path.c_str(), &status) != 0) failOpening(path.string());
    checkStatus(status, path.string(), limit);
}

std::string readInputFile(const std::filesystem::path& path, uint64_t limit) {
    const std::string name = path.string();
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) failOpening(name);
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat status;
    if (::fstat(fd, &status) != 0) failOpening(name);
    checkStatus(status, name, limit);
    std::string bytes;
    bytes.reserve(size_t(status.st_size));
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof(buffer));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) failOpening(name);
        if (n == 0) return bytes;
        if (bytes.size() + size_t(n) > limit) fail(name, "", "file is larger than " + sizeText(limit));  // it grew
        bytes.append(buffer, size_t(n));
    }
}

}  // namespace psdr
