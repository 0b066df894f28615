// Environment lighting and textures through the whole renderer: a constant envmap gives a plane
// radiance = albedo · L (the hemisphere integral of cos/π is 1); a single bright envmap texel gives
// the irradiance of its solid angle; a texture with a marked corner appears where the uv convention
// says; and images are bit-identical at 1 and 2 threads.
#include <gtest/gtest.h>

#include <psdr/core/parallel.h>
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

json lookDown(int w, int h, float fov = 40.0f) {
    return {{"eye", {0, 0, 3}}, {"target", {0, 0, 0}}, {"up", {0, 1, 0}},
            {"fov_y_deg", fov}, {"width", w},          {"height", h}};
}

TEST(Envmap, ConstantMapGivesAlbedoTimesRadiance) {
    TempDir dir;
    writeImage(Image(16, 8, Color(2.0f, 1.0f, 0.5f)), dir.path() / "sky.exr");
    const json scene = {
        {"camera", lookDown(4, 4, 10.0f)},
        {"materials", {{"grey", {{"type", "diffuse"}, {"albedo", {0.5, 0.25, 0.8}}}}}},
        {"shapes", {{{"name", "plane"}, {"type", "rectangle"}, {"size", {2, 2}}, {"material", "grey"}}}},
        {"envmap", {{"file", "sky.exr"}, {"scale", 1.5}}}};
    const auto s = loadJsonScene(dir, scene);
    EXPECT_FLOAT_EQ(s->lights->environmentProbability(), 1.0f);
    for (Method method : {Method::PT, Method::RIS}) {
        RenderOptions options;
        options.method = method;
        const PixelStatistics stats = pixelStatistics(*s, options, 1, 2, 20000);
        const double expected[3] = {0.5 * 3.0, 0.25 * 1.5, 0.8 * 0.75};
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(stats.mean[c], expected[c], 5.0 * stats.standardError[c] + 1e-6) << c;
    }
    // Camera rays that miss see the map itself.
    RenderOptions options;
    options.showProgress = false;
    options.spp = 1;
    json wide = scene;
    wide["camera"] = lookDown(8, 8, 120.0f);
    const Image image = loadJsonScene(dir, wide)->renderer().render(options).image;
    EXPECT_NEAR(image(0, 0).x, 3.0f, 1e-5f);
}

TEST(Envmap, SingleBrightTexelGivesItsSolidAngleIrradiance) {
    TempDir dir;
    const int w = 32, h = 16, tx = 20, ty = 5;
    Image sky(w, h);
    sky(tx, ty) = Color(100.0f);
    writeImage(sky, dir.path() / "sun.exr");
    // Plane normal: +z rotated by −90° about x is +y (up); the camera looks down onto it.
    const json scene = {{"camera",
                         {{"eye", {0, 3, 0}},
                          {"target", {0, 0, 0}},
                          {"up", {0, 0, -1}},
                          {"fov_y_deg", 10},
                          {"width", 4},
                          {"height", 4}}},
                        {"materials", {{"white", {{"type", "diffuse"}, {"albedo", {1.0, 1.0, 1.0}}}}}},
                        {"shapes",
                         {{{"name", "plane"},
                           {"type", "rectangle"},
                           {"size", {2, 2}},
                           {"material", "white"},
                           {"transform", {{"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", -90}}}}}}}},
                        {"envmap", {{"file", "sun.exr"}, {"rotate", 30}}}};
    const auto s = loadJsonScene(dir, scene);
    // Reference: E = ∫_texel L cosθ dω with cosθ = (ω · up) = cos of the polar angle, by quadrature
    // over the texel in (φ, θ): dω = sinθ dθ dφ.
    double E = 0.0;
    const int k = 200;
    for (int i = 0; i < k; ++i) {
        const double theta = M_PI * (ty + (i + 0.5) / k) / h;
        E += 100.0 * std::cos(theta) * std::sin(theta) * (M_PI / h / k) * (2.0 * M_PI / w);
    }
    for (Method method : {Method::PT, Method::RIS}) {
        RenderOptions options;
        options.method = method;
        const PixelStatistics stats = pixelStatistics(*s, options, 2, 1, 20000);
        EXPECT_NEAR(stats.mean[0], E / M_PI, 5.0 * stats.standardError[0] + 1e-6);
        EXPECT_GT(stats.mean[0], 0.1);
    }
}

TEST(Texture, MarkedCornerFollowsUVConvention) {
    TempDir dir;
    Image marked(4, 4, Color(1.0f));
    marked(0, 0) = Color(1.0f, 0.0f, 0.0f);  // top-left texel red
    writeImage(marked, dir.path() / "marked.png");
    writeImage(Image(8, 4, Color(1.0f)), dir.path() / "white.exr");
    const json scene = {
        {"camera", lookDown(64, 64, 40.0f)},
        {"materials", {{"paint", {{"type", "diffuse"}, {"albedo", {{"texture", "marked.png"}}}}}}},
        {"shapes", {{{"name", "canvas"}, {"type", "rectangle"}, {"size", {2, 2}}, {"material", "paint"}}}},
        {"envmap", {{"file", "white.exr"}}}};
    const auto s = loadJsonScene(dir, scene);
    // Texel-centre uv (1/8, 1/8) of the red texel is object point (−w/2 + w/8, +h/2 − h/8).
    const Camera& camera = s->scene.cameras[0];
    const auto redFilm = camera.project(Vec3(-0.75f, 0.75f, 0.0f));
    const auto whiteFilm = camera.project(Vec3(0.75f, -0.75f, 0.0f));
    ASSERT_TRUE(redFilm && whiteFilm);
    RenderOptions options;
    options.spp = 256;
    options.showProgress = false;
    const Image image = s->renderer().render(options).image;
    // Ratios cancel the lighting noise; a pixel is 1/14 of a texel, so bilinear blending with the
    // white neighbours adds at most a few percent of green at the red texel's centre.
    const Color red = image(int(redFilm->x), int(redFilm->y));
    const Color white = image(int(whiteFilm->x), int(whiteFilm->y));
    EXPECT_LT(red.y / red.x, 0.08f);
    EXPECT_LT(red.z / red.x, 0.08f);
    EXPECT_NEAR(white.y / white.x, 1.0f, 1e-4f);
    EXPECT_NEAR(white.x, 1.0f, 0.1f);
}

TEST(Determinism, SameImageAtOneAndTwoThreads) {
    const auto s = loadSceneFile(projectData("scenes/cornell/cornell.json"));
    RenderOptions options;
    options.spp = 4;
    options.showProgress = false;
    for (Method method : {Method::PT, Method::RIS}) {
        options.method = method;
        Image one, two;
        {
            ThreadLimit limit(1);
            one = s->renderer().render(options).image;
        }
        {
            ThreadLimit limit(2);
            two = s->renderer().render(options).image;
        }
        ASSERT_EQ(one.pixelCount(), two.pixelCount());
        for (size_t i = 0; i < one.pixelCount(); ++i) ASSERT_EQ(one[i], two[i]) << "pixel " << i;
        EXPECT_GT(one.mean().x, 0.0f);
    }
}

}  // namespace
}  // namespace psdr::test
