#include "core/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <string>
#include "core/error.h"

namespace psdr {

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : ".";
    if (!std::filesystem::is_directory(dir)) fail(target_.string(), "", "output directory does not exist");
    temporary_ = dir / ("." + target_.stem().string() + ".tmp" + std::to_string(::getpid()) +
                        target_.extension().string());
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ignored;
        std::filesystem::remove(temporary_, ignored);
    }
}

void AtomicFile::commit() {
    std::error_code error;
    std::filesystem::rename(temporary_, target_, error);
    if (error) fail(target_.string(), "", "cannot move finished file into place (" + error.message() + ")");
    committed_ = true;
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
    AtomicFile file(path);
    {
        std::ofstream out(file.temporaryPath(), std::ios::binary);
        out << text;
        out.flush();
        if (!out) fail(path.string(), "", "cannot write file");
    }
    file.commit();
}

}  // namespace psdr
