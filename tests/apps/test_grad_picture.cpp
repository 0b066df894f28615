// grad's false-colour picture as a user meets it: -o d.png writes the picture (colour bar
// included) instead of clamping the signed values, --scale fixes the range, a derivative of one
// sign gets the one-sided map, and bad scales are refused with one line and exit status 1.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include <psdr/core/colormap.h>
#include "tests/support/cli_runner.h"

namespace psdr::test {
namespace {

CommandResult run(const std::string& arguments, const TempDir& dir) { return runCli(PSDR_CLI, arguments, dir); }

// A floor under a small light, 16×12.
std::string writeScene(const TempDir& dir) {
    const nlohmann::json scene = {
        {"camera",
         {{"eye", {0, 0, 3}},
          {"target", {0, 0, 0}},
          {"up", {0, 1, 0}},
          {"fov_y_deg", 40},
          {"width", 16},
          {"height", 12}}},
        {"materials", {{"white", {{"type", "diffuse"}, {"albedo", {0.8, 0.8, 0.8}}}}}},
        {"shapes",
         {{{"name", "floor"}, {"type", "rectangle"}, {"size", {2, 2}}, {"material", "white"}},
          {{"name", "light"},
           {"type", "rectangle"},
           {"size", {0.5, 0.5}},
           {"emitter", {{"radiance", {10, 10, 10}}}},
           {"transform", {{"translate", {0.3, 0, 1}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
    return dir.write("scene.json", scene.dump()).string();
}

nlohmann::json readJson(const std::filesystem::path& path) { return nlohmann::json::parse(std::ifstream(path)); }

// An 8-bit sRGB pixel read back against the linear colour expected.
void expectPixel(const Image& png, int x, int y, const Color& expected, const std::string& what) {
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(linearToSrgb(png(x, y)[k]), linearToSrgb(expected[k]), 0.6f / 255.0f)
            << what << " (" << x << ", " << y << ")";
}

TEST(GradPicture, PngOutputIsTheFalseColourPictureWithItsBar) {
    TempDir dir;
    const std::string scene = writeScene(dir);
    const auto png = dir.path() / "d.png", stats = dir.path() / "s.json";
    const CommandResult r = run("grad " + scene + " --param light.radiance.g --method pt --spp 4 -o " + png.string() +
                                    " --stats " + stats.string(),
                                dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "d.exr"));
    EXPECT_NE(r.stderrText.find("wrote " + png.string() + " (false colour, one-sided: white 0"), std::string::npos)
        << r.stderrText;
    const nlohmann::json s = readJson(stats);
    EXPECT_EQ(s["png_colormap"], "positive");  // dI/dL ≥ 0 everywhere
    const float scale = s["png_scale"].get<float>();
    EXPECT_GT(scale, 0.0f);

    const Image picture = readImage(png);
    const ColourBarLayout bar = colourBarLayout(16);
    ASSERT_EQ(picture.width(), ColourBarLayout::kMinBarWidth);  // a 16-pixel image is padded for the labels
    ASSERT_EQ(picture.height(), 12 + bar.height);
    const int ramp = 12 + bar.rampTop + 1;
    expectPixel(picture, bar.x0, ramp, Color(1.0f), "ramp left (0)");
    expectPixel(picture, bar.x1, ramp, falseColour(scale, scale, ColourMap::Positive), "ramp right (scale)");
    expectPixel(picture, 100, 0, Color(1.0f), "padding");
}

TEST(GradPicture, ScaleFixesTheRange) {
    TempDir dir;
    const std::string scene = writeScene(dir);
    const std::string common = "grad " + scene + " --param light.translate.x --method pt --spp 4 --seed 3 ";
    const auto exr = dir.path() / "d.exr";
    for (const float scale : {0.25f, 1.0f}) {
        const auto stats = dir.path() / "s.json";
        const CommandResult r = run(
            common + "-o " + exr.string() + " --stats " + stats.string() + " --scale " + std::to_string(scale), dir);
        ASSERT_EQ(r.exitCode, 0) << r.stderrText;
        const nlohmann::json s = readJson(stats);
        EXPECT_FLOAT_EQ(s["png_scale"].get<float>(), scale);
        const ColourMap map = s["png_colormap"] == "diverging" ? ColourMap::Diverging : ColourMap::Positive;
        const Image d = readImage(exr), picture = readImage(dir.path() / "d.png");
        int saturated = 0;
        for (int y = 0; y < d.height(); ++y)
            for (int x = 0; x < d.width(); ++x) {
                expectPixel(picture, x, y, falseColour(average(d(x, y)), scale, map), "scale " + std::to_string(scale));
                saturated += std::abs(average(d(x, y))) >= scale;
            }
        if (scale == 0.25f) EXPECT_GT(saturated, 0);  // the fixed range saturates where the derivative is large
    }
    // -o x.png writes the same picture as the PNG beside -o d.exr: negative values are shown (blue),
    // not clamped to black.
    ASSERT_EQ(run(common + "-o " + (dir.path() / "x.png").string() + " --scale 1", dir).exitCode, 0);
    const Image beside = readImage(dir.path() / "d.png"), alone = readImage(dir.path() / "x.png");
    ASSERT_EQ(alone.pixelCount(), beside.pixelCount());
    for (size_t i = 0; i < alone.pixelCount(); ++i) EXPECT_EQ(alone[i], beside[i]) << i;
    int blue = 0;
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 16; ++x) blue += alone(x, y).z > alone(x, y).x + 0.1f;
    EXPECT_GT(blue, 0);
    // The same derivative under --colormap diverging: the ends of the bar are ±scale.
    ASSERT_EQ(run(common + "-o " + exr.string() + " --scale 2 --colormap diverging", dir).exitCode, 0);
    const Image picture = readImage(dir.path() / "d.png");
    const ColourBarLayout bar = colourBarLayout(16);
    expectPixel(picture, bar.x0, 12 + bar.rampTop, Color(0.02f, 0.1f, 0.8f), "diverging left");
    expectPixel(picture, bar.x1, 12 + bar.rampTop, Color(0.8f, 0.02f, 0.02f), "diverging right");
    expectPixel(picture, (bar.x0 + bar.x1) / 2, 12 + bar.rampTop, Color(1.0f), "diverging middle");
}

TEST(GradPicture, ContextPutsTheForwardImageUnderneath) {
    TempDir dir;
    const std::string scene = writeScene(dir);
    const std::string common = "grad " + scene + " --param light.translate.x --method pt --spp 4 --scale 1000 -o ";
    ASSERT_EQ(run(common + (dir.path() / "plain.png").string(), dir).exitCode, 0);
    ASSERT_EQ(run(common + (dir.path() / "context.png").string() + " --context", dir).exitCode, 0);
    const Image plain = readImage(dir.path() / "plain.png"), context = readImage(dir.path() / "context.png");
    // At a scale far above the derivative the plain picture is white and the context one shows the
    // lit floor as grey between 0.3 and 0.85 (sRGB).
    double lightest = 0.0, darkest = 1.0;
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 16; ++x) {
            EXPECT_GT(plain(x, y).y, 0.98f);
            const float grey = linearToSrgb(context(x, y).y);
            lightest = std::max(lightest, double(grey)), darkest = std::min(darkest, double(grey));
        }
    EXPECT_GE(darkest, 0.29);
    EXPECT_LE(lightest, 0.86);
    EXPECT_GT(lightest - darkest, 0.05);  // the image is there, not a flat grey
}

TEST(GradPicture, BadScalesAreRefused) {
    TempDir dir;
    const std::string scene = writeScene(dir);
    const auto out = dir.path() / "d.png";
    for (const char* bad : {"0", "-1", "nan", "inf", "abc"}) {
        const CommandResult r =
            run("grad " + scene + " --param light.radiance.g -o " + out.string() + " --scale " + bad, dir);
        EXPECT_EQ(r.exitCode, 1) << bad;
        EXPECT_EQ(r.stderrText.rfind("psdr-restir: error: grad: --scale: ", 0), 0u) << bad << ": " << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << bad;
    }
    const CommandResult r =
        run("grad " + scene + " --param light.radiance.g -o " + out.string() + " --colormap rainbow", dir);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.stderrText.find("--colormap: unknown value 'rainbow' (auto, diverging)"), std::string::npos)
        << r.stderrText;
}

}  // namespace
}  // namespace psdr::test
