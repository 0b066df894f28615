// The command line as a user meets it: bad input gets one clear line naming the file and the
// problem, a non-zero exit and no output file; good input writes the image and the stats JSON.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

CommandResult run(const std::string& arguments, const TempDir& dir) { return runCli(PSDR_CLI, arguments, dir); }

const char* const kGoodScene = kCliScene;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

struct BadCase {
    const char* name;
    std::string scene;
    const char* expected;  // must appear in the error line
};

TEST(Cli, BadInputGivesOneClearLineAndNoOutput) {
    const std::string good = kGoodScene;
    const std::vector<BadCase> cases = {
        {"malformed", "{\"camera\": ", "malformed JSON"},
        {"unknown_shape", replaced(good, "\"type\": \"rectangle\", \"size\": [2,2]", "\"type\": \"torus\""),
         "unknown shape type 'torus'"},
        {"missing_mesh",
         replaced(good, "\"type\": \"rectangle\", \"size\": [2,2]", "\"type\": \"mesh\", \"file\": \"nope.obj\""),
         "file not found"},
        {"missing_texture", replaced(good, "\"albedo\": [0.8,0.8,0.8]", "\"albedo\": {\"texture\": \"nope.png\"}"),
         "file not found"},
        {"negative_size", replaced(good, "[2,2]", "[-2,2]"), "shapes[0].size"},
        {"nan", replaced(good, "[2,2]", "[NaN,2]"), "malformed JSON"},
        {"overflow", replaced(good, "[2,2]", "[1e999,2]"), "number overflow"},
        {"empty",
         "{\"camera\": {\"eye\": [0,0,3], \"target\": [0,0,0], \"fov_y_deg\": 40, \"width\": 8, \"height\": 6}}",
         "empty"},
        {"no_emitter", replaced(good, "\"emitter\": {\"radiance\": [10,10,10]}", "\"material\": \"white\""),
         "no emitter"},
        {"unknown_material", replaced(good, "\"material\": \"white\"", "\"material\": \"black\""),
         "unknown material 'black'"},
        {"typo_field", replaced(good, "\"radiance\"", "\"radience\""), "radience: unknown field"},
        {"zero_width", replaced(good, "\"width\": 8", "\"width\": 0"), "camera.width"},
        {"duplicate_key", replaced(good, "\"width\": 8", "\"width\": 8, \"width\": 16"),
         "camera.width: key given twice in one object"},
        {"duplicate_shape_key", replaced(good, "\"size\": [2,2]", "\"size\": [2,2], \"size\": [3,3]"),
         "shapes[0].size: key given twice in one object"},
    };
    for (const BadCase& c : cases) {
        TempDir dir;
        const auto scene = dir.write(std::string(c.name) + ".json", c.scene);
        const auto out = dir.path() / "out.png";
        const CommandResult r = run("render " + scene.string() + " -o " + out.string() + " --spp 1", dir);
        EXPECT_NE(r.exitCode, 0) << c.name;
        EXPECT_NE(r.stderrText.find(c.expected), std::string::npos) << c.name << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(scene.filename().string()), std::string::npos) << c.name << ": " << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << c.name << ": " << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
        // Nothing half-written either (temporary files are removed).
        for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
            EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
    }
}

TEST(Cli, RenderWritesImageAndStats) {
    TempDir dir;
    const auto scene = dir.write("good.json", kGoodScene);
    for (const char* ext : {".png", ".exr"}) {
        const auto out = dir.path() / (std::string("out") + ext);
        const auto stats = dir.path() / "stats.json";
        const CommandResult r = run(
            "render " + scene.string() + " -o " + out.string() + " --spp 2 --method pt --stats " + stats.string(), dir);
        ASSERT_EQ(r.exitCode, 0) << r.stderrText;
        const Image image = readImage(out);
        EXPECT_EQ(image.width(), 8);
        EXPECT_EQ(image.height(), 6);
        const nlohmann::json s = nlohmann::json::parse(std::ifstream(stats));
        for (const char* key :
             {"seconds_load", "seconds_render", "seconds_per_frame", "frames", "spp", "rays", "peak_rss_mb"})
            EXPECT_TRUE(s.contains(key)) << key;
        EXPECT_EQ(s["spp"], 2);
        // 48 pixels × 2 camera rays, plus at most one shadow ray each.
        EXPECT_GE(s["rays"].get<int>(), 96);
        EXPECT_LE(s["rays"].get<int>(), 192);
    }
}

TEST(Cli, BadOptionsAreRejected) {
    TempDir dir;
    const auto scene = dir.write("good.json", kGoodScene);
    EXPECT_NE(
        run("render " + scene.string() + " -o " + (dir.path() / "a.png").string() + " --method magic", dir).exitCode,
        0);
    EXPECT_NE(run("render " + scene.string() + " -o " + (dir.path() / "a.tiff").string(), dir).exitCode, 0);
    EXPECT_NE(run("render " + scene.string() + " -o /nonexistent/dir/a.png", dir).exitCode, 0);
    EXPECT_NE(run("render " + (dir.path() / "missing.json").string() + " -o " + (dir.path() / "a.png").string(), dir)
                  .exitCode,
              0);
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.png"));
    EXPECT_EQ(run("--version", dir).exitCode, 0);
}

// grad writes the AD derivative image and its false-colour PNG; for the emitter radiance under PT
// with one emitter the image is exactly linear in the parameter for fixed samples, so --fd with
// common random numbers must agree with AD to float rounding.
TEST(Cli, GradMatchesFiniteDifferencesForALinearParameter) {
    TempDir dir;
    const auto scene = dir.write("good.json", kGoodScene);
    const auto ad = dir.path() / "d.exr", fd = dir.path() / "fd.exr", stats = dir.path() / "s.json";
    const std::string common = "grad " + scene.string() + " --param light.radiance.g --method pt --spp 4 ";
    ASSERT_EQ(run(common + "-o " + ad.string() + " --stats " + stats.string(), dir).exitCode, 0);
    ASSERT_EQ(run(common + "-o " + fd.string() + " --fd 0.5", dir).exitCode, 0);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "d.png"));
    const Image a = readImage(ad), f = readImage(fd);
    double largest = 0.0;
    for (size_t i = 0; i < a.pixelCount(); ++i) {
        largest = std::max(largest, double(a[i].y));
        EXPECT_NEAR(a[i].y, f[i].y, 1e-3f * std::abs(f[i].y) + 1e-6f) << i;
        EXPECT_EQ(a[i].x, 0.0f);  // the red channel does not depend on the green radiance
    }
    EXPECT_GT(largest, 0.0);
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(stats));
    EXPECT_EQ(s["param"], "light.radiance.g");
    EXPECT_GT(s["png_scale"].get<double>(), 0.0);
}

// render --method restir --frames writes the last frame, the mean and per-frame stats.
TEST(Cli, RestirFramesWriteLastFrameMeanAndStats) {
    TempDir dir;
    const auto scene = dir.write("good.json", kGoodScene);
    const auto last = dir.path() / "last.exr", mean = dir.path() / "mean.exr", stats = dir.path() / "s.json";
    const CommandResult r =
        run("render " + scene.string() + " -o " + last.string() + " --mean-out " + mean.string() +
                " --method restir --frames 5 --burn-in 2 --spp 2 --animate light.translate.z:0.01 --stats " +
                stats.string(),
            dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    EXPECT_EQ(readImage(last).width(), 8);
    EXPECT_GT(readImage(mean).mean().x, 0.0f);
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(stats));
    EXPECT_EQ(s["frames"], 5);
    EXPECT_EQ(s["burn_in"], 2);
    EXPECT_GT(s["seconds_reuse_thread"].get<double>(), 0.0);
    EXPECT_NEAR(s["seconds_per_frame"].get<double>() * 7.0, s["seconds_render"].get<double>(), 1e-9);
    EXPECT_NE(run("render " + scene.string() + " -o " + last.string() + " --animate light.translate.z", dir).exitCode,
              0);
    EXPECT_NE(
        run("render " + scene.string() + " -o " + last.string() + " --animate nothing.translate.z:1", dir).exitCode, 0);
}

TEST(Cli, GradRejectsBadSelectorsAndTerms) {
    TempDir dir;
    const auto scene = dir.write("good.json", kGoodScene);
    const auto out = dir.path() / "d.exr";
    const std::string base = "grad " + scene.string() + " -o " + out.string() + " --spp 1 ";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--param nothing.albedo.r", "no material named 'nothing'"},
        {"--param white.colour.r", "unknown parameter 'colour'"},
        {"--param white.albedo", "pick one component"},
        {"--param floor.vertices.x", "pick an element"},
        {"--param floor.vertices[99].x", "element index 99 out of range: i in [0, 3]"},
        {"--param light.translate.w", "'w' is not a component of light.translate (x, y or z)"},
        {"--param light.radiance.a", "'a' is not a component of light.radiance (r, g or b)"},
        {"--param lihgt.translate.x", "no shape named 'lihgt' (did you mean 'light'?) (shapes: floor, light)"},
        {"--param light.translte.x", "unknown parameter 'translte' (did you mean 'translate'?)"},
        {"--param whte.albedo.r", "no material named 'whte' (did you mean 'white'?) (materials: white)"},
        {"--param floor.radiance.r", "not an emitter"},
        {"--param light.translate.x --terms sideways", "unknown term 'sideways'"},
    };
    for (const auto& [arguments, expected] : cases) {
        const CommandResult r = run(base + arguments, dir);
        EXPECT_EQ(r.exitCode, 1) << arguments;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << arguments << ": " << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << arguments;
    }
}

// A texel selector gives the valid index range of the texture.
TEST(Cli, GradTextureSelectorsGiveTheIndexRange) {
    TempDir dir;
    writeImage(Image(4, 2, Color(0.5f)), dir.path() / "tex.exr");
    const auto scene = dir.write(
        "tex.json", replaced(kGoodScene, "\"albedo\": [0.8,0.8,0.8]", "\"albedo\": {\"texture\": \"tex.exr\"}"));
    const std::string base = "grad " + scene.string() + " -o " + (dir.path() / "d.exr").string() + " --spp 1 --param ";
    for (const auto& [selector, expected] : std::vector<std::pair<std::string, std::string>>{
             {"white.albedo.r", "pick an element: white.albedo[i].r with i in [0, 7] (8 texels, row-major)"},
             {"white.albedo[8].g", "element index 8 out of range: i in [0, 7] (8 texels, row-major)"}}) {
        const CommandResult r = run(base + selector, dir);
        EXPECT_EQ(r.exitCode, 1) << selector;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << selector << ": " << r.stderrText;
    }
    EXPECT_EQ(run(base + "white.albedo[7].b", dir).exitCode, 0);
}

// Every usage error exits with status 1 on one line in the project's wording: unknown options and
// commands get a suggestion, numbers say what they must be (NaN refused), bounds print short.
TEST(Cli, UsageErrorsAreOneLineWithStatusOne) {
    TempDir dir;
    const std::string scene = dir.write("good.json", kGoodScene).string(), out = (dir.path() / "a.png").string();
    const std::string render = "render " + scene + " -o " + out + " ";
    const std::string grad = "grad " + scene + " -o " + (dir.path() / "d.exr").string() + " --param light.radiance.g ";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {render + "--sppp 4", "render: unknown option '--sppp' (did you mean '--spp'?)"},
        {"rendr " + scene, "unknown command 'rendr' (did you mean 'render'?) (commands: render, grad, optimize)"},
        {"", "a command is needed: render, grad, optimize"},
        {"render " + scene, "render: --output is required"},
        {render + "--spp 2.5", "--spp: expected a whole number (got '2.5')"},
        {render + "--spp 0", "--spp: must be in [1, 1048576] (got '0')"},
        {render + "--threads -1", "--threads: must be at least 0 (got '-1')"},
        {render + "--method mlt", "--method: unknown value 'mlt' (pt, ris, restir)"},
        {render + "--method rsi", "--method: unknown value 'rsi' (did you mean 'ris'?)"},
        {render + "--radius nan", "--radius: must be a finite number (got 'nan')"},
        {render + "--radius 0", "--radius: must be positive (got '0')"},
        {render + "--normal-threshold nan", "--normal-threshold: must be a finite number (got 'nan')"},
        {render + "--confidence-cap nan", "--confidence-cap: must be a finite number (got 'nan')"},
        {grad + "--fd nan", "--fd: must be a finite number (got 'nan')"},
        {grad + "--fd -1", "--fd: must be positive (got '-1')"},
        {render + "extra", "render: unexpected argument 'extra'"},
        {render + "--seed abc", "render: --seed: expected a whole number (got 'abc')"},
        {render + "--spp", "render: --spp: needs a value"},
    };
    for (const auto& [arguments, expected] : cases) {
        const CommandResult r = run(arguments, dir);
        EXPECT_EQ(r.exitCode, 1) << arguments;
        EXPECT_EQ(r.stderrText.rfind("psdr-restir: error: ", 0), 0u) << arguments << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << arguments << ": " << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << arguments << ": " << r.stderrText;
        EXPECT_LT(r.stderrText.size(), 200u) << arguments << ": " << r.stderrText;
        EXPECT_EQ(r.stderrText.find("not in range"), std::string::npos) << arguments << ": " << r.stderrText;
    }
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(run("--help", dir).exitCode, 0);
    EXPECT_EQ(run("render --help", dir).exitCode, 0);
}

// Two outputs of one command may not be the same file: --stats would overwrite the image.
TEST(Cli, OutputsMustBeDistinctFiles) {
    TempDir dir;
    const std::string scene = dir.write("good.json", kGoodScene).string();
    const std::string image = (dir.path() / "a.exr").string(), png = (dir.path() / "d.png").string();
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"render " + scene + " -o " + image + " --stats " + image, "a.exr: --stats: is also the file of -o"},
        {"render " + scene + " -o " + image + " --mean-out " + (dir.path() / "." / "a.exr").string(),
         "--mean-out: is also the file of -o"},
        {"grad " + scene + " -o " + (dir.path() / "d.exr").string() + " --param light.radiance.g --stats " + png,
         "the false-colour PNG beside -o: is also the file of --stats"},
    };
    for (const auto& [arguments, expected] : cases) {
        const CommandResult r = run(arguments + " --spp 1", dir);
        EXPECT_EQ(r.exitCode, 1) << arguments;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << arguments << ": " << r.stderrText;
    }
    EXPECT_FALSE(std::filesystem::exists(image));
    EXPECT_FALSE(std::filesystem::exists(png));
}

// A scene far from the origin, far larger than its emitters, or beside one far-off shape renders
// too dark or black because of float precision; the command warns instead of writing such an
// image without a word.
TEST(Cli, ScenesThatDefeatFloatPrecisionAreWarnedAbout) {
    TempDir dir;
    nlohmann::json far = nlohmann::json::parse(kGoodScene);  // moved along the floor's normal
    far["camera"]["eye"] = {0, 0, 1e6 + 3};
    far["camera"]["target"] = {0, 0, 1e6};
    far["shapes"][0]["transform"] = {{"translate", {0, 0, 1e6}}};
    far["shapes"][1]["transform"]["translate"] = {0, 0, 1e6 + 1};
    nlohmann::json wide = nlohmann::json::parse(kGoodScene);
    wide["shapes"][0]["size"] = {1e6, 1e6};
    nlohmann::json box = nlohmann::json::parse(kGoodScene);
    box["shapes"].push_back({{"name", "box"},
                             {"type", "cube"},
                             {"size", 1},
                             {"material", "white"},
                             {"transform", {{"translate", {1e6, 0, 0}}}}});
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"far.json", "where floats are 0.119 apart, coarser than the ray offset"},
        {"wide.json", "exceeds a tenth of the smallest emitter"},
        {"box.json", "the ray offset 5 (1e-5 of the scene radius 5e+05) exceeds a tenth of the smallest emitter"},
    };
    dir.write("far.json", far.dump());
    dir.write("wide.json", wide.dump());
    dir.write("box.json", box.dump());
    for (const auto& [file, expected] : cases) {
        const CommandResult r =
            run("render " + (dir.path() / file).string() + " -o " + (dir.path() / "o.exr").string() + " --spp 1", dir);
        EXPECT_EQ(r.exitCode, 0) << file << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find("psdr-restir: warning: "), std::string::npos) << file << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << file << ": " << r.stderrText;
    }
    const CommandResult good = run(
        "render " + dir.write("good.json", kGoodScene).string() + " -o " + (dir.path() / "o.exr").string() + " --spp 1",
        dir);
    EXPECT_EQ(good.stderrText.find("warning"), std::string::npos) << good.stderrText;
}

// An albedo texture with a negative texel (possible in EXR) is refused, naming the texel.
TEST(Cli, NegativeAlbedoTexelsAreRefused) {
    TempDir dir;
    Image texture(4, 2, Color(0.5f));
    texture[6] = Color(0.5f, -0.25f, 0.5f);
    writeImage(texture, dir.path() / "neg.exr");
    const auto scene = dir.write(
        "neg.json", replaced(kGoodScene, "\"albedo\": [0.8,0.8,0.8]", "\"albedo\": {\"texture\": \"neg.exr\"}"));
    const CommandResult r =
        run("render " + scene.string() + " -o " + (dir.path() / "o.exr").string() + " --spp 1", dir);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.stderrText.find("neg.json: materials.white.albedo.texture: neg.exr: pixel (2, 1) is negative (-0.25); "
                                "an albedo must not be negative"),
              std::string::npos)
        << r.stderrText;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "o.exr"));
}

// Errors from the file system (a symbolic link loop) are one line naming the file, status 1.
TEST(Cli, FileSystemErrorsNameTheFile) {
    TempDir dir;
    const std::filesystem::path loop = dir.path() / "loop.json";
    std::filesystem::create_symlink(loop, loop);
    const CommandResult r = run("render " + loop.string() + " -o " + (dir.path() / "o.exr").string(), dir);
    EXPECT_EQ(r.exitCode, 1) << r.stderrText;
    EXPECT_NE(r.stderrText.find("psdr-restir: error: " + loop.string() + ": "), std::string::npos) << r.stderrText;
    EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << r.stderrText;
}

// A scene whose emitters all have zero power renders black (and differentiates to zero) under
// every method: zero radiance, an all-zero or scale-0 environment map, a Mitsuba radiance of 0.
TEST(Cli, DarkScenesRenderBlack) {
    TempDir dir;
    Image zeros(4, 2), ones(4, 2);
    for (Color& c : ones.pixels()) c = Color(1.0f);
    writeImage(zeros, dir.path() / "zero.exr");
    writeImage(ones, dir.path() / "one.exr");
    const std::string good = kGoodScene;
    const std::string floorOnly = replaced(good, R"(,
    {"name": "light", "type": "rectangle", "size": [0.5,0.5], "emitter": {"radiance": [10,10,10]},
     "transform": {"translate": [0,0,1], "rotate": {"axis": [1,0,0], "angle_deg": 180}}}
  ])",
                                           "\n  ]");
    const std::vector<std::filesystem::path> scenes = {
        dir.write("zero_radiance.json", replaced(good, "[10,10,10]", "[0,0,0]")),
        dir.write("zero_envmap.json",
                  replaced(floorOnly, "\n  ]\n}", "\n  ],\n  \"envmap\": {\"file\": \"zero.exr\"}\n}")),
        dir.write("scale0_envmap.json",
                  replaced(floorOnly, "\n  ]\n}", "\n  ],\n  \"envmap\": {\"file\": \"one.exr\", \"scale\": 0}\n}")),
        dir.write("zero_radiance.xml", R"(<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
  </sensor>
  <shape type="rectangle" id="floor"><bsdf type="diffuse"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.25"/><rotate x="1" angle="180"/><translate z="1"/></transform>
    <emitter type="area"><spectrum name="radiance" value="0"/></emitter>
  </shape>
</scene>
)"),
    };
    for (const std::filesystem::path& scene : scenes)
        for (const char* method : {"pt", "ris", "restir"}) {
            const std::string what = scene.filename().string() + " " + method;
            const auto out = dir.path() / "out.exr";
            const CommandResult r =
                run("render " + scene.string() + " -o " + out.string() + " --spp 2 --frames 2 --method " + method, dir);
            ASSERT_EQ(r.exitCode, 0) << what << ": " << r.stderrText;
            const Image image = readImage(out);
            for (size_t i = 0; i < image.pixelCount(); ++i) ASSERT_EQ(image[i], Color(0.0f)) << what << " pixel " << i;
            if (std::string(method) != "pt") continue;  // the derivative passes share the light sampler
            const CommandResult g =
                run("grad " + scene.string() + " -o " + out.string() + " --param floor.translate.x --spp 2 --method pt",
                    dir);
            ASSERT_EQ(g.exitCode, 0) << what << ": " << g.stderrText;
            const Image derivative = readImage(out);
            for (size_t i = 0; i < derivative.pixelCount(); ++i)
                ASSERT_EQ(derivative[i], Color(0.0f)) << what << " pixel " << i;
        }
}

// Radiance must not become negative, whether in the scene or through --animate; the run is
// refused before any frame and writes nothing.
TEST(Cli, AnimatingRadianceBelowZeroIsRefused) {
    TempDir dir;
    const auto scene = dir.write("good.json", kGoodScene);
    const auto out = dir.path() / "out.exr";
    for (const char* step : {"-10", "-6"}) {
        const CommandResult r = run("render " + scene.string() + " -o " + out.string() +
                                        " --spp 1 --frames 3 --animate light.radiance.r:" + step,
                                    dir);
        EXPECT_EQ(r.exitCode, 1) << step;
        EXPECT_NE(r.stderrText.find("--animate: light.radiance: must not be negative"), std::string::npos)
            << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << step;
    }
    // Down to exactly zero is a dark light, not an error.
    EXPECT_EQ(
        run("render " + scene.string() + " -o " + out.string() + " --spp 1 --frames 3 --animate light.radiance.r:-5",
            dir)
            .exitCode,
        0);
}

// A write that fails part-way (a full disk) is an error: exit 1 naming the file, and neither the
// truncated file nor a temporary one is left. The image is noisy enough to need several KiB.
void expectFailedWritesLeaveNothing(const std::string& cli, const std::filesystem::path& outputDir,
                                    const TempDir& dir) {
    const auto scene =
        dir.write("big.json", replaced(kGoodScene, "\"width\": 8, \"height\": 6", "\"width\": 96, \"height\": 64"));
    for (const char* name : {"n.png", "n.exr"}) {
        const auto out = outputDir / name;
        const CommandResult r =
            runCli(cli, "render " + scene.string() + " -o " + out.string() + " --spp 1 --method pt", dir);
        EXPECT_EQ(r.exitCode, 1) << name << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(out.string() + ": cannot write"), std::string::npos) << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << name;
    }
    for (const auto& entry : std::filesystem::directory_iterator(outputDir))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// A file size limit of 1 KiB (ulimit -f, with SIGXFSZ ignored so that write() fails with EFBIG)
// makes every output write fail part-way, without root.
TEST(Cli, WritesCutShortByAFileSizeLimitFail) {
    TempDir dir;
    expectFailedWritesLeaveNothing(std::string("trap '' XFSZ; ulimit -f 1; exec ") + PSDR_CLI, dir.path(), dir);
}

// The same on a real full disk: a 64 KiB tmpfs filled to the last byte (needs root to mount).
TEST(Cli, WritesToAFullDiskFail) {
    TempDir dir;
    const auto disk = dir.path() / "disk";
    std::filesystem::create_directory(disk);
    if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=64k") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs (needs root): " << std::strerror(errno);
    {
        std::ofstream filler(disk / "filler", std::ios::binary);
        const std::string block(4096, 'x');
        while (filler.write(block.data(), std::streamsize(block.size()))) {}
    }
    expectFailedWritesLeaveNothing(PSDR_CLI, disk, dir);
    EXPECT_EQ(::umount2(disk.c_str(), MNT_DETACH), 0) << std::strerror(errno);
}

// Every file a scene names must be a regular file: a FIFO or /dev/zero as the scene, a texture,
// an environment map or a mesh blocked or never ended. Each is refused at once, naming the file.
TEST(Cli, SpecialFilesAreRefused) {
    TempDir dir;
    const auto fifo = dir.path() / "fifo.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::filesystem::create_symlink("/dev/zero", dir.path() / "zero.exr");
    std::filesystem::create_symlink(fifo, dir.path() / "fifo.json");
    std::filesystem::create_symlink(fifo, dir.path() / "fifo.obj");
    const std::string good = kGoodScene;
    const std::vector<std::pair<std::filesystem::path, std::string>> cases = {
        {dir.path() / "fifo.json", "fifo.json: not a regular file (a FIFO)"},
        {dir.write("texture.json",
                   replaced(good, "\"albedo\": [0.8,0.8,0.8]", "\"albedo\": {\"texture\": \"fifo.png\"}")),
         "fifo.png: not a regular file (a FIFO)"},
        {dir.write("zero_texture.json",
                   replaced(good, "\"albedo\": [0.8,0.8,0.8]", "\"albedo\": {\"texture\": \"zero.exr\"}")),
         "zero.exr: not a regular file (a character device)"},
        {dir.write("envmap.json", replaced(good, "\n  ]\n}", "\n  ],\n  \"envmap\": {\"file\": \"zero.exr\"}\n}")),
         "zero.exr: not a regular file (a character device)"},
        {dir.write("mesh.json", replaced(good, "\"type\": \"rectangle\", \"size\": [2,2]",
                                         "\"type\": \"mesh\", \"file\": \"fifo.obj\"")),
         "fifo.obj: not a regular file (a FIFO)"},
    };
    for (const auto& [scene, expected] : cases) {
        const auto out = dir.path() / "out.exr";
        const CommandResult r = run("render " + scene.string() + " -o " + out.string() + " --spp 1", dir);
        EXPECT_EQ(r.exitCode, 1) << scene;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << scene << ": " << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << scene;
    }
}

// Coordinates beyond what ray tracing handles (Embree aborted with exit 134 near 1e20) and
// singular scales are refused with the field, at load and when --animate moves a shape there.
TEST(Cli, CoordinatesBeyondRayTracingAreRefused) {
    TempDir dir;
    const std::string good = kGoodScene;
    const std::vector<BadCase> cases = {
        {"translate", replaced(good, "\"translate\": [0,0,1]", "\"translate\": [0,1e20,1]"),
         "shapes[1].transform: vertex 0 lies at"},
        {"scale", replaced(good, "\"translate\": [0,0,1]", "\"translate\": [0,0,1], \"scale\": 1e20"),
         "shapes[1].transform.scale: the product of the scale factors"},
        {"tiny_scale", replaced(good, "\"translate\": [0,0,1]", "\"translate\": [0,0,1], \"scale\": 1e-20"),
         "shapes[1].transform.scale: the product of the scale factors"},
        {"eye", replaced(good, "\"eye\": [0,0,3]", "\"eye\": [0,0,3e20]"), "camera.eye: the eye lies at"},
    };
    for (const BadCase& c : cases) {
        const auto scene = dir.write(std::string(c.name) + ".json", c.scene);
        const auto out = dir.path() / "out.exr";
        const CommandResult r = run("render " + scene.string() + " -o " + out.string() + " --spp 1", dir);
        EXPECT_EQ(r.exitCode, 1) << c.name << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(c.expected), std::string::npos) << c.name << ": " << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << c.name << ": " << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
    }
    const auto scene = dir.write("good.json", good);
    const auto out = dir.path() / "out.exr";
    const CommandResult r =
        run("render " + scene.string() + " -o " + out.string() + " --spp 1 --frames 2 --animate light.translate.y:1e20",
            dir);
    EXPECT_EQ(r.exitCode, 1) << r.stderrText;
    EXPECT_NE(r.stderrText.find("shapes.light: vertex 0 lies at"), std::string::npos) << r.stderrText;
    EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace psdr::test
