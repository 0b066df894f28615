// Forward direct illumination against closed forms: Lambert's polygon irradiance under a
// rectangular emitter, cosine-power (spot) emitters, one-sidedness, and PT/RIS agreement on a
// scene with occlusion and many lights. Each comparison is a z-test per pixel: the estimate's
// own standard error from n independent camera samples, |z| < 5 for every pixel (with ≤ 64 pixels
// a false alarm has probability < 4e-5), plus mean z² in a band around 1 to catch variance bugs.
#include <gtest/gtest.h>

#include <cmath>
#include "../support/analytic.h"
#include "../support/scenes.h"
#include "../support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

json camera(Vec3 eye, Vec3 target, float fov, int w, int h, Vec3 up = {0, 1, 0}) {
    return {{"eye", {eye.x, eye.y, eye.z}}, {"target", {target.x, target.y, target.z}}, {"up", {up.x, up.y, up.z}},
            {"fov_y_deg", fov}, {"width", w}, {"height", h}};
}

// Irradiance at p (normal +z) from a downward-facing square emitter of side s centred at c with
// radiance L·cos^n, by midpoint quadrature (k×k cells: error ~ (s/k)²/r², far below the test noise).
double quadratureIrradiance(const glm::dvec3& p, const glm::dvec3& c, double s, double L, double n, int k = 200) {
    double sum = 0.0;
    const double cell = s / k;
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            const glm::dvec3 x = c + glm::dvec3(-s / 2 + (i + 0.5) * cell, -s / 2 + (j + 0.5) * cell, 0.0);
            const glm::dvec3 d = x - p;
            const double r2 = glm::dot(d, d), r = std::sqrt(r2);
            const double cos0 = d.z / r, cos1 = d.z / r;  // emitter normal −z, receiver normal +z
            sum += L * std::pow(cos0, n) * cos0 * cos1 / r2 * cell * cell;
        }
    return sum;
}

json floorAndLight(float exponent, bool lightFacesFloor) {
    json rotate = lightFacesFloor ? json{{"axis", {1, 0, 0}}, {"angle_deg", 180}} : json{{"axis", {1, 0, 0}}, {"angle_deg", 0}};
    return {{"materials", {{"white", {{"type", "diffuse"}, {"albedo", {0.5, 0.5, 0.5}}}}}},
            {"shapes",
             {{{"name", "floor"}, {"type", "rectangle"}, {"size", {4, 4}}, {"material", "white"}},
              {{"name", "light"},
               {"type", "rectangle"},
               {"size", {1, 1}},
               {"emitter", {{"radiance", {5, 5, 5}}, {"exponent", exponent}}},
               {"transform", {{"translate", {0, 0, 1}}, {"rotate", rotate}}}}}}};
}

class LambertTest : public ::testing::TestWithParam<Method> {};

TEST_P(LambertTest, PlaneUnderRectangularEmitterMatchesPolygonIrradiance) {
    TempDir dir;
    json scene = floorAndLight(0.0f, true);
    // The pinhole sits between floor and emitter, looking down: it sees the lit floor only.
    scene["camera"] = camera({0.3f, 0.2f, 0.8f}, {0.3f, 0.2f, 0.0f}, 70.0f, 8, 8);
    const auto s = loadJsonScene(dir, scene);
    const std::vector<glm::dvec3> light = {{-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, 0.5, 1}};
    RenderOptions options;
    options.method = GetParam();
    options.ris.candidates = 4;
    ZTest z;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const double reference =
                pixelAverage(s->scene.cameras[0], x, y, [&](glm::dvec3 p) { return 0.5 / M_PI * lambertIrradiance(p, light, 5.0); });
            const PixelStatistics stats = pixelStatistics(*s, options, x, y, 3000);
            for (int c = 0; c < 3; ++c) z.add(stats.mean[c], stats.standardError[c], reference);
        }
    // Channels are identical (grey), so 64 independent pixel z-scores.
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_GT(z.meanZ2(), 0.5);
    EXPECT_LT(z.meanZ2(), 1.6);
}

TEST_P(LambertTest, SpotExponentFollowsCosinePower) {
    TempDir dir;
    json scene = floorAndLight(20.0f, true);
    scene["shapes"][1]["size"] = {0.3, 0.3};
    scene["camera"] = camera({0.4f, 0.0f, 0.9f}, {0.4f, 0.0f, 0.0f}, 60.0f, 8, 8);
    const auto s = loadJsonScene(dir, scene);
    RenderOptions options;
    options.method = GetParam();
    ZTest z;
    for (int y = 0; y < 8; y += 2)
        for (int x = 0; x < 8; x += 2) {
            const double reference = pixelAverage(s->scene.cameras[0], x, y, [&](glm::dvec3 p) {
                return 0.5 / M_PI * quadratureIrradiance(p, {0, 0, 1}, 0.3, 5.0, 20.0, 60);
            });
            const PixelStatistics stats = pixelStatistics(*s, options, x, y, 3000);
            z.add(stats.mean[0], stats.standardError[0], reference);
        }
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 2.0);
}

INSTANTIATE_TEST_SUITE_P(Methods, LambertTest, ::testing::Values(Method::PT, Method::RIS),
                         [](const auto& info) { return methodName(info.param); });

TEST(Emitter, IsOneSided) {
    TempDir dir;
    json scene = floorAndLight(0.0f, false);  // light faces up, away from the floor
    scene["camera"] = camera({0.0f, -2.0f, 0.5f}, {0.0f, 0.0f, 0.5f}, 60.0f, 16, 16, {0, 0, 1});
    scene["shapes"][0]["size"] = {40, 40};
    const auto s = loadJsonScene(dir, scene);
    RenderOptions options;
    options.spp = 16;
    options.showProgress = false;
    const Image image = s->renderer().render(options).image;
    // The floor below receives nothing: every pixel is black except the emitter seen edge-on
    // (the camera is level with it, so it covers no pixel centre region).
    EXPECT_EQ(image.mean(), Color(0.0f));

    // From above the light's front is seen with exactly its radiance; from below (back) nothing.
    json above = scene;
    above["camera"] = camera({0.0f, 0.0f, 3.0f}, {0.0f, 0.0f, 1.0f}, 5.0f, 4, 4);
    const auto a = loadJsonScene(dir, above);
    const Image front = a->renderer().render(options).image;
    EXPECT_NEAR(front(2, 2).x, 5.0f, 1e-5f);
    above["camera"] = camera({0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, 1.0f}, 5.0f, 4, 4);
    const auto b = loadJsonScene(dir, above);
    EXPECT_EQ(b->renderer().render(options).image(2, 2), Color(0.0f));
}

TEST(Emitter, SpotRadianceSeenByCameraFollowsCosinePower) {
    TempDir dir;
    json scene = floorAndLight(8.0f, false);
    // Camera 30° off the emitter normal: seen radiance L·cos^8(30°).
    const float angle = glm::radians(30.0f);
    scene["camera"] = camera({3.0f * std::sin(angle), 0.0f, 1.0f + 3.0f * std::cos(angle)}, {0, 0, 1}, 2.0f, 4, 4);
    const auto s = loadJsonScene(dir, scene);
    RenderOptions options;
    options.spp = 1024;  // averages the ±0.25° spread of view directions within the pixel
    options.showProgress = false;
    const Image image = s->renderer().render(options).image;
    // The emitter normal is +z; pixel (2, 2) looks along the ray through its centre.
    const float cosTheta = -s->scene.cameras[0].direction(2.5f, 2.5f).z;
    EXPECT_NEAR(image(2, 2).x, 5.0 * std::pow(cosTheta, 8.0), 3e-3);
}

// PT and RIS (with and without visibility in the target) estimate the same integral on a scene
// with an occluder and eight lights of very different power.
TEST(Estimators, PTAndRISAgreeWithOcclusionAndManyLights) {
    TempDir dir;
    const json scene = occludedManyLights();
    const auto s = loadJsonScene(dir, scene);
    RenderOptions pt, ris, risNoV;
    pt.method = Method::PT;
    ris.method = risNoV.method = Method::RIS;
    ris.ris.candidates = risNoV.ris.candidates = 8;
    risNoV.ris.visibilityInTarget = false;
    ris.seed = 7;
    risNoV.seed = 11;
    ZTest withV, withoutV;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const PixelStatistics a = pixelStatistics(*s, pt, x, y, 4000);
            const PixelStatistics b = pixelStatistics(*s, ris, x, y, 1000);
            const PixelStatistics c = pixelStatistics(*s, risNoV, x, y, 1000);
            for (int k = 0; k < 3; ++k) {
                const double seAB = std::hypot(a.standardError[k], b.standardError[k]);
                const double seAC = std::hypot(a.standardError[k], c.standardError[k]);
                withV.add(b.mean[k], seAB, a.mean[k]);
                withoutV.add(c.mean[k], seAC, a.mean[k]);
            }
        }
    EXPECT_LT(withV.maxAbsZ, 5.0);
    EXPECT_LT(withoutV.maxAbsZ, 5.0);
    EXPECT_LT(withV.meanZ2(), 1.6);
    EXPECT_LT(withoutV.meanZ2(), 1.6);
}

}  // namespace
}  // namespace psdr::test
