// The committed paper-analogue scenes (data/scenes/paper, docs/bench-scenes.md): each scene file
// (scene.json and the paper-lighting variant) loads and renders to a finite, non-zero image from
// every camera, its bench.json names parameters that resolve on it, and the generator reproduces
// every committed file byte for byte.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <nlohmann/json.hpp>

#include <psdr/core/parameters.h>
#include <psdr/integrators/pipeline/frame_sequence.h>
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

namespace fs = std::filesystem;

const char* const kScenes[] = {"knot", "key", "pig", "tree", "oxalis", "painting", "kitty", "octagon", "worldmap"};
const std::set<std::string> kPaperLightingScenes = {"knot", "key", "tree", "oxalis", "painting"};

fs::path sceneFolder(const std::string& name) { return projectData("scenes/paper/" + name); }

std::string fileText(const fs::path& path) {
    std::ifstream file(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

// The parameter block a `grad --param` selector picks from: "a.vertices[3].z" → "a.vertices".
std::string blockOf(const std::string& selector) {
    static const std::regex form(R"(^(.+?)(\[[0-9]+\])?(\.[xyzrgb])?$)");
    std::smatch match;
    return std::regex_match(selector, match, form) ? match[1].str() : selector;
}

nlohmann::json benchFile(const std::string& name) {
    return nlohmann::json::parse(fileText(sceneFolder(name) / "bench.json"));
}

// The scene files bench.json names: the scene and, where there is one, its paper-lighting variant.
std::vector<fs::path> sceneFiles(const std::string& name) {
    const nlohmann::json bench = benchFile(name);
    std::vector<fs::path> files = {sceneFolder(name) / bench.at("scene").get<std::string>()};
    if (bench.contains("paper_lighting"))
        files.push_back(sceneFolder(name) / bench.at("paper_lighting").get<std::string>());
    return files;
}

void expectFiniteNonZeroFromEveryCamera(const fs::path& file) {
    const auto loaded = loadSceneFile(file);
    const std::vector<Camera> cameras = loaded->scene.cameras;
    for (size_t k = 0; k < cameras.size(); ++k) {
        const Camera& c = cameras[k];
        loaded->scene.cameras[k] = Camera(c.eye(), c.eye() + c.forward(), c.up(), c.fovYDegrees(), 32, 32);
        RenderOptions options;
        options.spp = 4;
        options.camera = int(k);
        options.showProgress = false;
        const Color mean = loaded->renderer().render(options).image.mean();
        EXPECT_TRUE(isFinite(mean)) << file << " camera " << k;
        EXPECT_GT(average(mean), 1e-3f) << file << " camera " << k;
    }
}

class PaperScene : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperScene, RendersFiniteNonZeroFromEveryCamera) {
    for (const fs::path& file : sceneFiles(GetParam())) expectFiniteNonZeroFromEveryCamera(file);
}

TEST_P(PaperScene, HasAPaperLightingVariantWhereIssue23AsksForOne) {
    EXPECT_EQ(benchFile(GetParam()).contains("paper_lighting"), kPaperLightingScenes.count(GetParam()) == 1);
}

TEST_P(PaperScene, BenchFileNamesParametersOfTheScene) {
    const nlohmann::json bench = benchFile(GetParam());
    for (const auto& [key, value] : bench.items())
        EXPECT_TRUE(std::set<std::string>({"version", "scene", "paper_lighting", "paper", "derivatives", "optimize"})
                        .count(key))
            << key;
    EXPECT_EQ(bench.at("version"), 1);
    EXPECT_FALSE(bench.at("paper").get<std::string>().empty());

    std::vector<std::string> selectors, blocks = bench.at("optimize").get<std::vector<std::string>>();
    ASSERT_FALSE(bench.at("derivatives").empty());
    for (const auto& d : bench.at("derivatives")) {
        for (const auto& [key, value] : d.items())
            EXPECT_TRUE(std::set<std::string>({"param", "terms", "animate"}).count(key)) << key;
        selectors.push_back(d.at("param"));
        if (d.contains("animate")) selectors.push_back(parseAnimation(d.at("animate")).selector);
        ASSERT_FALSE(d.at("terms").empty());
        for (const std::string term : d.at("terms"))
            EXPECT_TRUE(std::set<std::string>({"interior", "primary", "pixel", "secondary"}).count(term)) << term;
    }
    for (const std::string& s : selectors)
        if (std::find(blocks.begin(), blocks.end(), blockOf(s)) == blocks.end()) blocks.push_back(blockOf(s));
    for (const fs::path& file : sceneFiles(GetParam())) {
        const Scene scene = loadScene(file);
        const ParameterSet parameters(scene, blocks, "bench.json");
        for (const std::string& s : selectors) EXPECT_NO_THROW(parameters.scalarIndex(s)) << file << " " << s;
    }
}

INSTANTIATE_TEST_SUITE_P(PaperScenes, PaperScene, ::testing::ValuesIn(kScenes),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

// Every file under `root`, relative to it.
std::set<fs::path> filesUnder(const fs::path& root) {
    std::set<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(root))
        if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), root));
    return files;
}

TEST(PaperScenes, GeneratorReproducesTheCommittedFiles) {
    TempDir dir;
    const fs::path out = dir.path() / "paper";
    const std::string command = std::string(PSDR_MAKE_SCENES) + " " + out.string() + " >/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const fs::path committed = projectData("scenes/paper");
    const std::set<fs::path> files = filesUnder(out);
    EXPECT_EQ(files, filesUnder(committed));
    for (const fs::path& f : files) EXPECT_TRUE(fileText(out / f) == fileText(committed / f)) << f << " differs";
}

}  // namespace
}  // namespace psdr::test
