// Write-then-rename: output appears under its final name only when complete, so an interrupted or
// failed write never leaves a truncated file where the user expects a result.
#pragma once
#include <filesystem>

namespace psdr {

class AtomicFile {
public:
    explicit AtomicFile(std::filesystem::path target);
    ~AtomicFile();  // removes the temporary file unless commit() succeeded
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Same directory and extension as the target (writers choose their format by extension).
    const std::filesystem::path& temporaryPath() const { return temporary_; }
    void commit();

private:
    std::filesystem::path target_, temporary_;
    bool committed_ = false;
};

// Writes text to path atomically.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace psdr
