// Replays every input the fuzzers ever failed on (fuzz/regressions/<loader>/) and the seed corpus
// (fuzz/corpus/<loader>/) through the fuzz entry points in the normal build: each must load or be
// rejected with a psdr::Error, nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/fuzz_loaders.h"

namespace psdr::fuzz {
namespace {

const char* const kLoaders[] = {"scene_json", "mitsuba_xml", "mesh", "gltf", "optimize_config"};

size_t replay(const std::filesystem::path& directory, Loader loader) {
    size_t count = 0;
    if (!std::filesystem::is_directory(directory)) return 0;
    for (const auto& entry : std::filesystem::directory_iterator(directory)) {
        if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        SCOPED_TRACE(entry.path().string());
        EXPECT_NO_THROW(load(loader, bytes));
        ++count;
    }
    return count;
}

TEST(FuzzRegressions, ReplayRegressionsAndCorpus) {
    size_t corpus = 0;
    for (const char* name : kLoaders) {
        const std::filesystem::path root = std::filesystem::path(PSDR_SOURCE_DIR) / "fuzz";
        replay(root / "regressions" / name, parseLoader(name));
        corpus += replay(root / "corpus" / name, parseLoader(name));
    }
    EXPECT_GT(corpus, 0u);
}

}  // namespace
}  // namespace psdr::fuzz
