// The command line options of issue 28 (usability 3, 5, 6 and small defects): --resolution and -D
// on render, grad and optimize; warnings for options that do nothing and for scenes whose emitters
// light nothing the camera sees; progress lines in logs; --seed, --target-visibility and a
// truncated PNG texture refused in one line of ours.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <nlohmann/json.hpp>

#include <psdr/core/image.h>
#include "tests/support/cli_runner.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

CommandResult run(const std::string& arguments, const TempDir& dir) { return runCli(PSDR_CLI, arguments, dir); }

const char* const kScene = kCliScene;  // a floor under a small light that faces it

// The same in Mitsuba XML, its film size and albedo given by <default>s, its height by $h alone
// (which must then come from -D).
const char* kXmlScene = R"(<scene version="3.0.0">
  <default name="res" value="8"/>
  <default name="albedo" value="0.8"/>
  <sensor type="perspective">
    <float name="fov" value="40"/><string name="fov_axis" value="y"/>
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="$res"/><integer name="height" value="$h"/></film>
  </sensor>
  <shape type="rectangle" id="floor"><bsdf type="diffuse" id="paint"><rgb name="reflectance" value="$albedo"/></bsdf></shape>
  <shape type="rectangle" id="light">
    <transform name="to_world"><scale value="0.25"/><rotate x="1" angle="180"/><translate z="1"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter>
  </shape>
</scene>
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

size_t lines(const std::string& text) { return size_t(std::count(text.begin(), text.end(), '\n')); }

nlohmann::json stats(const std::filesystem::path& file) { return nlohmann::json::parse(std::ifstream(file)); }

// A one-line usage or input error with exit status 1 that says `expected`.
void expectError(const CommandResult& r, const std::string& expected, const std::string& what) {
    EXPECT_EQ(r.exitCode, 1) << what << ": " << r.stderrText;
    EXPECT_EQ(r.stderrText.rfind("psdr-restir: error: ", 0), 0u) << what << ": " << r.stderrText;
    EXPECT_NE(r.stderrText.find(expected), std::string::npos) << what << ": " << r.stderrText;
    EXPECT_EQ(lines(r.stderrText), 1u) << what << ": " << r.stderrText;
}

// A glTF scene (the Cameras sample, emissive so that it is lit): fixed at 256 pixels high before
// --resolution.
std::filesystem::path writeGltfScene(const TempDir& dir) {
    nlohmann::json gltf =
        nlohmann::json::parse(std::ifstream(std::string(PSDR_SOURCE_DIR) + "/fuzz/corpus/gltf/Cameras.gltf"));
    gltf["materials"] = nlohmann::json::array({{{"emissiveFactor", {1, 1, 1}}}});
    for (auto& mesh : gltf["meshes"])
        for (auto& primitive : mesh["primitives"]) primitive["material"] = 0;
    return dir.write("cameras.gltf", gltf.dump());
}

TEST(CliOptions, ResolutionSetsTheFilmOfEveryFormat) {
    TempDir dir;
    const auto json = dir.write("scene.json", kScene), xml = dir.write("scene.xml", kXmlScene),
               gltf = writeGltfScene(dir);
    const auto out = dir.path() / "out.exr", s = dir.path() / "s.json";
    const std::string tail = " -o " + out.string() + " --spp 1 --stats " + s.string();
    struct Case {
        std::filesystem::path scene;
        std::string extra;
        int width, height;  // without --resolution
    };
    for (const Case& c : {Case{json, "", 8, 6}, Case{xml, " -D h=8", 8, 8}, Case{gltf, "", 256, 256}}) {
        CommandResult r = run("render " + c.scene.string() + tail + c.extra, dir);
        ASSERT_EQ(r.exitCode, 0) << c.scene << ": " << r.stderrText;
        EXPECT_EQ(stats(s)["width"], c.width) << c.scene;
        EXPECT_EQ(stats(s)["height"], c.height) << c.scene;
        r = run("render " + c.scene.string() + tail + c.extra + " --resolution 12x5", dir);
        ASSERT_EQ(r.exitCode, 0) << c.scene << ": " << r.stderrText;
        EXPECT_EQ(readImage(out).width(), 12) << c.scene;
        EXPECT_EQ(readImage(out).height(), 5) << c.scene;
    }
    // grad too: the derivative image has the film's size.
    ASSERT_EQ(run("grad " + json.string() + " --param light.radiance.g --resolution 7x3" + tail, dir).exitCode, 0);
    EXPECT_EQ(readImage(out).width(), 7);
    EXPECT_EQ(readImage(out).height(), 3);

    const std::string render = "render " + json.string() + " -o " + out.string() + " --resolution ";
    expectError(run(render + "0x5", dir), "render: --resolution: width and height must be in [1, 16384] (got '0x5')",
                "0x5");
    expectError(run(render + "16385x2", dir), "--resolution: width and height must be in [1, 16384]", "16385x2");
    expectError(run(render + "abc", dir), "render: --resolution: expected WIDTHxHEIGHT, e.g. 640x480 (got 'abc')",
                "abc");
    expectError(run(render + "5x", dir), "expected WIDTHxHEIGHT", "5x");
    expectError(run(render + "5x5x5", dir), "expected WIDTHxHEIGHT", "5x5x5");
}

TEST(CliOptions, DefinesSetMitsubaDefaults) {
    TempDir dir;
    const auto json = dir.write("scene.json", kScene), xml = dir.write("scene.xml", kXmlScene);
    const auto out = dir.path() / "out.exr";
    const std::string render = "render " + xml.string() + " -o " + out.string() + " --spp 1 ";
    // A <default> replaced, and a $name without a default given.
    ASSERT_EQ(run(render + "-D res=5 -D h=4", dir).exitCode, 0);
    EXPECT_EQ(readImage(out).width(), 5);
    EXPECT_EQ(readImage(out).height(), 4);
    // The floor's albedo halved halves the image (the same samples: the same seed).
    ASSERT_EQ(run(render + "-D h=4", dir).exitCode, 0);
    const float full = readImage(out).mean().x;
    ASSERT_EQ(run(render + "-D h=4 -D albedo=0.4", dir).exitCode, 0);
    EXPECT_GT(full, 0.0f);
    EXPECT_NEAR(readImage(out).mean().x, 0.5f * full, 1e-4f * full);
    ASSERT_EQ(
        run("grad " + xml.string() + " -o " + out.string() + " --spp 1 -D h=3 --param light.radiance.g", dir).exitCode,
        0);
    EXPECT_EQ(readImage(out).height(), 3);

    expectError(run(render + "-D h=4 -D ress=5", dir),
                "scene.xml: -D: 'ress' is not a parameter of the scene (did you mean 'res'?) (its <default> "
                "parameters: albedo, res)",
                "undeclared name");
    expectError(run(render + "-D h=4 -D h=5", dir), "-D: 'h' is given twice", "twice");
    expectError(run(render + "-D h", dir), "render: -D: expected NAME=VALUE (got 'h')", "no value");
    expectError(run(render + "-D a-b=1", dir), "-D: a parameter name has only letters, digits and '_' (got 'a-b=1')",
                "bad name");
    expectError(run("render " + json.string() + " -o " + out.string() + " -D res=5", dir),
                "scene.json: -D: only Mitsuba XML scenes have <default> parameters to set (this is a JSON scene)",
                "JSON scene");
    expectError(run("grad " + json.string() + " -o " + out.string() + " --param light.radiance.g -D res=5", dir),
                "only Mitsuba XML scenes have <default> parameters", "grad on a JSON scene");
}

// optimize: --resolution and -D apply to the scene and the target scene, are echoed in the
// config the run writes, and target images must have the film size they give.
TEST(CliOptions, OptimizeTakesResolutionAndDefines) {
    TempDir dir;
    dir.write("scene.xml", kXmlScene);
    dir.write("truth.xml", replaced(kXmlScene, "value=\"0.8\"", "value=\"0.5\""));
    const auto config = dir.write("config.json", R"({"scene": "scene.xml", "target_scene": "truth.xml", "target_spp": 4,
        "parameters": [{"name": "paint.albedo", "lr": 0.01}], "iterations": 2, "spp": 1})");
    const auto outdir = dir.path() / "run";
    const std::string optimize = "optimize " + config.string() + " -o " + outdir.string() + " ";
    CommandResult r = run(optimize + "-D h=4 --resolution 6x3", dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    const nlohmann::json echoed = nlohmann::json::parse(std::ifstream(outdir / "config.json"));
    EXPECT_EQ(echoed["resolution"], nlohmann::json({6, 3}));
    EXPECT_EQ(echoed["defines"]["h"], "4");
    EXPECT_EQ(readImage(outdir / "targets" / "view0.exr").width(), 6);
    // --resume needs the same options: without them the config differs.
    r = run(optimize + "--resume", dir);
    EXPECT_EQ(r.exitCode, 1) << r.stderrText;

    expectError(run(optimize + "--overwrite -D h=4 -D hh=1", dir), "-D: 'hh' is not a parameter of the scene",
                "undeclared");
    expectError(run(optimize + "--overwrite --resolution 0x1", dir),
                "optimize: --resolution: width and height must be in", "0x1");

    // Target images must have the film size --resolution gives.
    const auto json = dir.write("scene.json", kScene);
    ASSERT_EQ(run("render " + json.string() + " -o " + (dir.path() / "view.exr").string() + " --spp 1", dir).exitCode,
              0);
    const auto images = dir.write("images.json", R"({"scene": "scene.json", "targets": ["view.exr"],
        "parameters": [{"name": "white.albedo", "lr": 0.01}], "iterations": 1, "spp": 1})");
    const std::string fromImages = "optimize " + images.string() + " -o " + (dir.path() / "run2").string() + " ";
    expectError(run(fromImages + "--resolution 4x4", dir),
                "images.json: targets[0]: image is 8x6 but camera 0 of the scene is 4x4", "targets at another size");
    expectError(run(fromImages + "-D res=4", dir),
                "images.json: defines: only Mitsuba XML scenes have <default> parameters", "-D without an XML scene");
}

TEST(CliOptions, OptionsThatDoNothingAreWarnedAbout) {
    TempDir dir;
    const auto scene = dir.write("scene.json", kScene);
    const std::string out = (dir.path() / "out.exr").string();
    const std::string render = "render " + scene.string() + " -o " + out + " --spp 1 ";
    const std::string grad = "grad " + scene.string() + " -o " + out + " --spp 1 ";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {render + "--animate light.translate.z:0.1", "--animate: does nothing with one frame"},
        {render + "--method pt --candidates 4", "--candidates: does nothing with --method pt"},
        {render + "--method pt --target-visibility 0", "--target-visibility: does nothing with --method pt"},
        {render + "--method ris --neighbours 2", "--neighbours: does nothing with --method ris (a ReSTIR option)"},
        {render + "--method ris --frames 2 --burn-in 1", "--burn-in: does nothing with --method ris"},
        {grad + "--param white.albedo.r --terms primary",
         "--terms: primary: none of these terms depends on white.albedo (it needs interior): the derivative image is "
         "zero"},
        {grad + "--param light.radiance.g --terms pixel,secondary", "none of these terms depends on light.radiance"},
        {grad + "--param light.translate.x --terms interior --boundary reparam --fd 0.01",
         "--terms: does nothing with --fd"},
        {grad + "--param light.translate.x --terms primary --boundary reparam",
         "--terms: primary: none of these terms depends on light.translate (it needs interior)"},
    };
    for (const auto& [arguments, expected] : cases) {
        const CommandResult r = run(arguments, dir);
        EXPECT_EQ(r.exitCode, 0) << arguments << ": " << r.stderrText;
        EXPECT_EQ(r.stderrText.rfind("psdr-restir: warning: ", 0), 0u) << arguments << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << arguments << ": " << r.stderrText;
    }
    // No warning for a normal run, nor for the options where they do something.
    for (const std::string& arguments :
         {render, render + "--method ris --candidates 4 --target-visibility 0",
          render + "--method restir --frames 2 --burn-in 1 --neighbours 2 --animate light.translate.z:0.01",
          render + "--method pt", grad + "--param white.albedo.r --terms interior",
          grad + "--param light.translate.x --terms primary,pixel",
          grad + "--param light.translate.x --boundary reparam"}) {
        const CommandResult r = run(arguments, dir);
        EXPECT_EQ(r.exitCode, 0) << arguments << ": " << r.stderrText;
        EXPECT_EQ(r.stderrText.find("warning"), std::string::npos) << arguments << ": " << r.stderrText;
    }
}

TEST(CliOptions, EmittersFacingAwayAreWarnedAbout) {
    TempDir dir;
    const std::string out = (dir.path() / "out.exr").string();
    const std::string light = R"("transform": {"translate": [0,0,1], "rotate": {"axis": [1,0,0], "angle_deg": 180}})";
    // Beside the view, facing away from the floor (+y): the image is black.
    const auto away =
        dir.write("away.json",
                  replaced(kScene, light,
                           R"("transform": {"translate": [0,2,0.5], "rotate": {"axis": [1,0,0], "angle_deg": -90}})"));
    // The same light turned towards the floor: lit.
    const auto towards =
        dir.write("towards.json",
                  replaced(kScene, light,
                           R"("transform": {"translate": [0,2,0.5], "rotate": {"axis": [1,0,0], "angle_deg": 90}})"));
    // Facing up, at the camera: the camera sees the light itself, which is not black.
    const auto seen = dir.write("seen.json", replaced(kScene, light, R"("transform": {"translate": [0,0,1]})"));
    // Looking away from everything.
    const auto nothing = dir.write("nothing.json", replaced(kScene, "\"target\": [0,0,0]", "\"target\": [0,0,6]"));

    CommandResult r = run("render " + away.string() + " -o " + out + " --spp 4", dir);
    EXPECT_EQ(r.exitCode, 0) << r.stderrText;
    EXPECT_EQ(r.stderrText,
              "psdr-restir: warning: " + away.string() +
                  ": every emitter faces away from what the camera sees: the image shows no reflected light\n");
    EXPECT_EQ(readImage(out).mean().x, 0.0f);
    r = run("grad " + away.string() + " -o " + out + " --spp 1 --param white.albedo.r", dir);
    EXPECT_NE(r.stderrText.find("every emitter faces away"), std::string::npos) << r.stderrText;
    r = run("render " + nothing.string() + " -o " + out + " --spp 1", dir);
    EXPECT_NE(r.stderrText.find("the camera sees no surface and the scene has no environment map: the image is black"),
              std::string::npos)
        << r.stderrText;
    for (const auto& lit : {towards, seen}) {
        r = run("render " + lit.string() + " -o " + out + " --spp 4", dir);
        EXPECT_EQ(r.exitCode, 0) << r.stderrText;
        EXPECT_EQ(r.stderrText, "") << lit;
        EXPECT_GT(readImage(out).mean().x, 0.0f) << lit;
    }
}

// In a log (stderr is a file here) a long run prints a progress line every interval; the interval
// comes from PSDR_PROGRESS_INTERVAL, the tests' hook, so that a run of a second shows several.
TEST(CliOptions, ProgressLinesInLogs) {
    TempDir dir;
    const auto scene = dir.write(
        "scene.json", replaced(replaced(kScene, "\"width\": 8", "\"width\": 96"), "\"height\": 6", "\"height\": 96"));
    const std::string out = (dir.path() / "out.exr").string();
    const std::string fast = std::string("PSDR_PROGRESS_INTERVAL=0.05 ") + PSDR_CLI;
    const std::regex line(R"(psdr-restir render: \d+% \(frame \d of 3\), \d+\.\d s elapsed(, about \d+\.\d s left)?)");
    CommandResult r =
        runCli(fast, "render " + scene.string() + " -o " + out + " --spp 64 --frames 3 --method ris", dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    std::istringstream in(r.stderrText);
    size_t count = 0, estimates = 0;
    for (std::string text; std::getline(in, text); ++count) {
        EXPECT_TRUE(std::regex_match(text, line)) << text;
        estimates += text.find("left") != std::string::npos;
    }
    EXPECT_GE(count, 2u) << r.stderrText;
    EXPECT_GE(estimates, 1u) << r.stderrText;
    // At the default interval (5 s) a short run prints none.
    r = run("render " + scene.string() + " -o " + out + " --spp 1", dir);
    EXPECT_EQ(r.stderrText, "");

    // grad, and optimize with its finish time.
    r = runCli(fast, "grad " + scene.string() + " -o " + out + " --spp 32 --param light.translate.x", dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    EXPECT_NE(r.stderrText.find("psdr-restir grad: "), std::string::npos) << r.stderrText;
    ASSERT_EQ(run("render " + scene.string() + " -o " + (dir.path() / "view.exr").string() + " --spp 4", dir).exitCode,
              0);
    const auto config = dir.write("config.json", R"({"scene": "scene.json", "targets": ["view.exr"],
        "parameters": [{"name": "white.albedo", "lr": 0.01}], "iterations": 40, "spp": 4})");
    r = runCli(fast, "optimize " + config.string() + " -o " + (dir.path() / "run").string(), dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    const std::regex optimizeLine(
        R"(psdr-restir optimize: \d+% \(iteration \d+ of 40\), \d+\.\d s elapsed, about \d+\.\d s left, ends about \d\d:\d\d:\d\d \w+)");
    bool found = false;
    std::istringstream log(r.stderrText);
    for (std::string text; std::getline(log, text);) found = found || std::regex_match(text, optimizeLine);
    EXPECT_TRUE(found) << r.stderrText;
}

TEST(CliOptions, SmallDefects) {
    TempDir dir;
    const auto scene = dir.write("scene.json", kScene);
    const std::string render = "render " + scene.string() + " -o " + (dir.path() / "out.exr").string() + " ";
    expectError(run(render + "--seed -1", dir), "render: --seed: must not be negative (got '-1')", "--seed -1");
    expectError(run(render + "--seed 18446744073709551616", dir), "--seed: must be at most 18446744073709551615",
                "--seed 2^64");
    EXPECT_EQ(run(render + "--seed 18446744073709551615 --spp 1", dir).exitCode, 0);
    expectError(run(render + "--target-visibility 2", dir), "render: --target-visibility: must be 0 or 1 (got '2')",
                "2");
    expectError(run(render + "--target-visibility true", dir), "--target-visibility: must be 0 or 1 (got 'true')",
                "true");

    // A truncated PNG texture: our one line, not libpng's "libpng error: …" before it.
    std::ifstream png(std::string(PSDR_SOURCE_DIR) + "/data/assets/gltf/BoxTextured/glTF/CesiumLogoFlat.png",
                      std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 1500u);
    for (const size_t cut : {size_t(200), size_t(1500)}) {
        dir.write("cut.png", bytes.substr(0, cut));
        const auto textured = dir.write(
            "textured.json", replaced(kScene, "\"albedo\": [0.8,0.8,0.8]", "\"albedo\": {\"texture\": \"cut.png\"}"));
        const CommandResult r = run("render " + textured.string() + " -o " + (dir.path() / "out.exr").string(), dir);
        expectError(r, "cut.png: cannot", "PNG cut at " + std::to_string(cut));
        EXPECT_EQ(r.stderrText.find("libpng"), std::string::npos) << r.stderrText;
    }
}

}  // namespace
}  // namespace psdr::test
