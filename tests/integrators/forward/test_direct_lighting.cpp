// Forward direct illumination against closed forms: Lambert's polygon irradiance under a
// rectangular emitter, cosine-power (spot) emitters, one-sidedness, and PT/RIS agreement on a
// scene with occlusion and many lights. Each comparison is a z-test per pixel: the estimate's
// own standard error from n independent camera samples, |z| < 5 for every pixel (with ≤ 64 pixels
// a false alarm has probability < 4e-5), plus mean z² in a band around 1 to catch variance bugs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <psdr/core/error.h>
#include "tests/support/analytic.h"
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

json camera(Vec3 eye, Vec3 target, float fov, int w, int h, Vec3 up = {0, 1, 0}) {
    return {{"eye", {eye.x, eye.y, eye.z}},
            {"target", {target.x, target.y, target.z}},
            {"up", {up.x, up.y, up.z}},
            {"fov_y_deg", fov},
            {"width", w},
            {"height", h}};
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
    json rotate =
        lightFacesFloor ? json{{"axis", {1, 0, 0}}, {"angle_deg", 180}} : json{{"axis", {1, 0, 0}}, {"angle_deg", 0}};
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
            const double reference = pixelAverage(
                s->scene.cameras[0], x, y, [&](glm::dvec3 p) { return 0.5 / M_PI * lambertIrradiance(p, light, 5.0); });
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

// Irradiance at p from the square of json floorAndLight (side 1 at z = 1, facing down) made
// smooth with width δ: L·w(u, v), w the falloff of core/emitter.h, by midpoint quadrature.
double smoothSquareIrradiance(const glm::dvec3& p, double L, double width, int k = 400) {
    const auto s = [width](double t) {
        const double x = std::clamp(t / width, 0.0, 1.0);
        return x * x * (3.0 - 2.0 * x);
    };
    double sum = 0.0;
    const double cell = 1.0 / k;
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            const double u = (i + 0.5) * cell, v = (j + 0.5) * cell;
            const glm::dvec3 d = glm::dvec3(u - 0.5, v - 0.5, 1.0) - p;
            const double r2 = glm::dot(d, d), cosine = d.z / std::sqrt(r2);
            sum += L * s(u) * s(1 - u) * s(v) * s(1 - v) * cosine * cosine / r2 * cell * cell;
        }
    return sum;
}

TEST_P(LambertTest, SmoothEmitterMatchesQuadrature) {
    TempDir dir;
    json scene = floorAndLight(0.0f, true);
    scene["shapes"][1]["emitter"]["smooth"] = 0.3;
    scene["camera"] = camera({0.3f, 0.2f, 0.8f}, {0.3f, 0.2f, 0.0f}, 70.0f, 8, 8);
    const auto s = loadJsonScene(dir, scene);
    RenderOptions options;
    options.method = GetParam();
    options.ris.candidates = 4;
    ZTest z;
    for (int y = 0; y < 8; y += 2)
        for (int x = 0; x < 8; x += 2) {
            const double reference = pixelAverage(s->scene.cameras[0], x, y, [&](glm::dvec3 p) {
                return 0.5 / M_PI * smoothSquareIrradiance(p, 5.0, 0.3, 80);
            });
            const PixelStatistics stats = pixelStatistics(*s, options, x, y, 3000);
            z.add(stats.mean[0], stats.standardError[0], reference);
        }
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 2.0);
    // The falloff lowers the irradiance noticeably (a bug that ignored it would pass no z-test).
    const glm::dvec3 below(0.3, 0.2, 0.0);
    EXPECT_LT(smoothSquareIrradiance(below, 5.0, 0.3), 0.8 * quadratureIrradiance(below, {0, 0, 1}, 1.0, 5.0, 0.0));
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

TEST(Emitter, SmoothRadianceSeenByCameraIsFullInsideAndZeroAtTheBorder) {
    TempDir dir;
    json scene = floorAndLight(0.0f, false);
    scene["shapes"][1]["emitter"]["smooth"] = 0.25;
    // 4×4 pixels looking straight down at the whole unit square: pixel centres at u, v = 1/8, 3/8, ...
    scene["camera"] =
        camera({0.0f, 0.0f, 3.0f}, {0.0f, 0.0f, 1.0f}, 2.0f * float(std::atan(0.5 / 2.0) * 180.0 / M_PI), 4, 4);
    const auto s = loadJsonScene(dir, scene);
    const AreaEmitter& e = s->scene.emitters[0];
    EXPECT_EQ(e.falloff(0.5f, 0.5f), 1.0f);
    EXPECT_EQ(e.falloff(0.0f, 0.5f), 0.0f);
    EXPECT_EQ(e.falloff(0.5f, 1.0f), 0.0f);
    EXPECT_NEAR(e.falloff(0.125f, 0.5f), 0.5f, 1e-6f);  // smoothstep(1/2)
    EXPECT_EQ(e.emitted(1.0f, Vec2(0.3f, 0.7f)), Color(5.0f));
    // The camera looks straight down (film ∥ emitter, so pixels map linearly onto it) at 4×4
    // pixels of side 1/4. With width 1/4 the inner pixels see exactly L; a border pixel averages
    // smoothstep over [0, 1], 1/2, on each border axis: 5/2 on the edges, 5/4 in the corners.
    RenderOptions options;
    options.spp = 4096;
    options.showProgress = false;
    const Image image = s->renderer().render(options).image;
    EXPECT_NEAR(image(1, 1).x, 5.0f, 1e-4f);
    EXPECT_NEAR(image(2, 2).x, 5.0f, 1e-4f);
    EXPECT_NEAR(image(0, 0).x, 1.25f, 0.1f);  // standard error ≈ 0.02
    EXPECT_NEAR(image(3, 3).x, 1.25f, 0.1f);
    EXPECT_NEAR(image(0, 1).x, 2.5f, 0.1f);
}

TEST(Emitter, SmoothFieldErrorsNameTheFileAndField) {
    TempDir dir;
    const auto expectError = [&](json scene, const std::string& problem) {
        scene["camera"] = camera({0.0f, 0.0f, 3.0f}, {0.0f, 0.0f, 1.0f}, 30.0f, 4, 4);
        try {
            loadJsonScene(dir, scene);
            ADD_FAILURE() << "no error for " << problem;
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("shapes[1].emitter.smooth"), std::string::npos) << what;
            EXPECT_NE(what.find(problem), std::string::npos) << what;
            EXPECT_NE(what.find(".json"), std::string::npos) << what;
        }
    };
    for (const json& bad : {json(0.0), json(-0.1), json(0.6), json("wide")}) {
        json scene = floorAndLight(0.0f, true);
        scene["shapes"][1]["emitter"]["smooth"] = bad;
        expectError(scene, bad.is_string() ? "number" : bad.get<double>() > 0.5 ? "(0, 0.5]" : "must be positive");
    }
    json disk = floorAndLight(0.0f, true);
    disk["shapes"][1] = {
        {"name", "light"}, {"type", "disk"}, {"radius", 0.5}, {"emitter", {{"radiance", {5, 5, 5}}, {"smooth", 0.2}}}};
    expectError(disk, "only rectangle emitters can be smooth");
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
