// Numerical stress suite (issue 11): degenerate geometry, emitters touching receivers, grazing
// angles, r → 0, radiance over 16 decades, zero and non-finite texels, extreme scene scales,
// empty neighbour queries and degenerate reservoirs. Every image, derivative image and dL/dθ must
// be finite (a non-finite sample is dropped and counted), and where the integrand is finite the
// estimate must agree with a reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>

#include <psdr/core/error.h>
#include <psdr/reservoir/spatiotemporal_reuse.h>
#include "stress_util.h"
#include "tests/support/scenes.h"

namespace psdr::test {
namespace {

using nlohmann::json;

json lightAbove(json transform, json size = {1, 1}, json radiance = {5, 4, 3}) {
    return {{"name", "light"},
            {"type", "rectangle"},
            {"size", size},
            {"emitter", {{"radiance", radiance}}},
            {"transform", transform}};
}

const json kFacingDown = {{"axis", {1, 0, 0}}, {"angle_deg", 180}};

// A floor and an emitter, both OBJ meshes full of degenerate triangles: zero area (collinear),
// a zero-length edge (two coincident corners), all three corners coincident, and a 1e-7-wide
// sliver, next to ordinary triangles.
TEST(Stress, DegenerateAndSliverTriangles) {
    TempDir dir;
    const std::string degenerate =
        "v 2 0 0\nv 3 0 0\nv 4 0 0\n"                   // 4-6: collinear
        "v 0.5 0.5 0\nv 0.5 0.5 0\nv 1 1 0\n"           // 7-9: 7 and 8 coincide
        "v -1 -1 0\n"                                   // 10: a face of three copies of it
        "v -2 -0.5 0\nv 2 -0.5 0\nv -2 -0.4999999 0\n"  // 11-13: sliver
        "f 4 5 6\nf 7 8 9\nf 10 10 10\nf 11 12 13\n";
    dir.write("floor.obj", "v -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\n" + degenerate + "f 1 2 3\nf 1 3 4\n");
    dir.write("light.obj",
              "v -0.5 -0.5 1\nv -0.5 0.5 1\nv 0.5 0.5 1\nv 0.5 -0.5 1\n" + degenerate + "f 1 2 3\nf 1 3 4\n");
    json scene = floorUnderLight();
    scene["shapes"] = {
        {{"name", "floor"}, {"type", "mesh"}, {"file", "floor.obj"}, {"material", "floor"}},
        {{"name", "light"}, {"type", "mesh"}, {"file", "light.obj"}, {"emitter", {{"radiance", {5, 4, 3}}}}}};
    auto s = differentiableScene(dir, scene, {"floor.vertices", "light.vertices", "floor.albedo", "light.radiance"});
    const EstimatorRun run = runAllEstimators(*s);
    EXPECT_GT(imageMean(run.pt), 0.0);
}

// An emitter 1e-6 above the floor (r → 0 in the geometry term near it) and one standing through
// the floor (emitter and receiver intersect along a line the camera sees).
TEST(Stress, EmittersTouchingAndIntersectingReceivers) {
    TempDir dir;
    for (const json& transform :
         {json{{"translate", {0.1, 0, 1e-6}}, {"rotate", kFacingDown}},
          json{{"translate", {0.3, 0.2, 0}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 90}}}}}) {
        SCOPED_TRACE(transform.dump());
        json scene = floorUnderLight();
        scene["shapes"][1] = lightAbove(transform);
        auto s = differentiableScene(dir, scene, {"light.translate", "light.rotate", "floor.albedo"});
        const EstimatorRun run = runAllEstimators(*s);
        EXPECT_GT(imageMean(run.ris), 0.0);
    }
}

// cos θ → 0 at both ends: an emitter facing sideways at floor level, and a camera 0.01 above the
// floor looking along it.
TEST(Stress, GrazingAngles) {
    TempDir dir;
    json scene = floorUnderLight();
    scene["shapes"][1] =
        lightAbove({{"translate", {0.3, 0.2, 0.25}}, {"rotate", {{"axis", {0, 1, 0}}, {"angle_deg", 90}}}}, {0.5, 0.5});
    scene["camera"] = {
        {"eye", {-1.5, 0.2, 0.01}}, {"target", {0.3, 0.2, 0}}, {"fov_y_deg", 30}, {"width", 8}, {"height", 8}};
    auto s = differentiableScene(dir, scene, {"light.translate", "light.rotate", "floor.albedo", "light.radiance"});
    runAllEstimators(*s);
}

// Radiance 1e-8 … 1e8: with common random numbers the image scales with the radiance (PT
// exactly; RIS's selection depends only on ratios of target values).
TEST(Stress, RadianceOverSixteenDecades) {
    TempDir dir;
    std::vector<Image> images[2];
    const double scales[] = {1e-8, 1.0, 1e8};
    for (double scale : scales) {
        json scene = floorUnderLight();
        scene["shapes"][1]["emitter"]["radiance"] = {5 * scale, 4 * scale, 3 * scale};
        auto s = differentiableScene(dir, scene, {"light.radiance", "floor.albedo"});
        const EstimatorRun run = runAllEstimators(*s);
        EXPECT_EQ(run.nonFinite, 0u);
        images[0].push_back(run.pt);
        images[1].push_back(run.ris);
    }
    for (const auto& byScale : images)
        for (size_t k : {0, 2})
            for (size_t i = 0; i < byScale[1].pixelCount(); ++i)
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(byScale[k][i][c] / scales[k], byScale[1][i][c], 1e-4 * byScale[1][i][c])
                        << "pixel " << i;
}

// A radiance whose products overflow float: those samples are dropped and counted, the image
// stays finite. (RIS and ReSTIR drop them before they are counted: an infinite target weight
// makes W NaN, which fails W > 0.)
TEST(Stress, OverflowingSamplesAreCountedAndDropped) {
    TempDir dir;
    json scene = floorUnderLight();
    scene["shapes"][1]["emitter"]["radiance"] = {3e38, 3e38, 3e38};
    scene["shapes"][1]["size"] = {20, 20};  // 1/pdf = 400 pushes L·f·G/pdf past the float range
    auto s = differentiableScene(dir, scene, {"floor.albedo"});
    const EstimatorRun run = runAllEstimators(*s);
    EXPECT_GT(run.nonFinite, 0u);
}

// Numbers that are finite in JSON but not as floats are rejected at load, naming the field.
TEST(Stress, NumbersBeyondFloatRangeAreRejected) {
    TempDir dir;
    json scene = floorUnderLight();
    scene["shapes"][1]["emitter"]["radiance"] = {1e39, 1, 1};
    dir.write("scene.json", scene.dump());
    try {
        loadScene(dir.path() / "scene.json");
        FAIL() << "accepted a radiance of 1e39";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("shapes[1].emitter.radiance[0]"), std::string::npos) << e.what();
    }
    scene = floorUnderLight();
    scene["shapes"][1]["transform"]["translate"] = {0, 0, -1e300};
    dir.write("scene.json", scene.dump());
    EXPECT_THROW(loadScene(dir.path() / "scene.json"), Error);
}

// The whole scene scaled by 1e-3 … 1e4 (sizes, positions, camera): irradiance is scale invariant,
// so the image must match the unit-scale one within the noise.
TEST(Stress, HugeAndTinySceneScales) {
    TempDir dir;
    auto scaled = [](double k) {
        json scene = floorUnderLight();
        scene["camera"]["eye"] = {0.3 * k, 0.2 * k, 0.8 * k};
        scene["camera"]["target"] = {0.3 * k, 0.2 * k, 0.0};
        scene["shapes"][0]["size"] = {4 * k, 4 * k};
        scene["shapes"][1] = lightAbove({{"translate", {0.1 * k, 0, 1 * k}}, {"rotate", kFacingDown}}, {k, k});
        return scene;
    };
    double reference[3] = {0, 0, 0};
    for (double k : {1.0, 1e-3, 1e4}) {
        SCOPED_TRACE(k);
        auto s = differentiableScene(dir, scaled(k), {"light.translate", "floor.albedo"});
        const EstimatorRun run = runAllEstimators(*s, 16);
        const double means[3] = {imageMean(run.pt), imageMean(run.ris), imageMean(run.restir)};
        for (int m = 0; m < 3; ++m) {
            if (k == 1.0) reference[m] = means[m];
            EXPECT_NEAR(means[m], reference[m], 0.03 * reference[m]) << "method " << m;
        }
    }
}

// Albedo textures with zero texels: black where they are, finite gradients everywhere.
TEST(Stress, TextureWithZeros) {
    TempDir dir;
    Image texture(4, 4, Color(0.0f));
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            if ((x + y) % 2) texture(x, y) = Color(0.5f);
    writeImage(texture, dir.path() / "checker.exr");
    auto s =
        differentiableScene(dir, floorUnderLight({{"texture", "checker.exr"}}), {"floor.albedo", "light.radiance"});
    runAllEstimators(*s);
}

// NaN and infinite texels are rejected at load with the file and the pixel, for albedo textures
// and environment maps.
TEST(Stress, NonFiniteTexelsAreRejectedAtLoad) {
    TempDir dir;
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Image texture(3, 2, Color(0.5f));
        texture(2, 1) = Color(0.5f, bad, 0.5f);
        writeImage(texture, dir.path() / "bad.exr");
        json textured = floorUnderLight({{"texture", "bad.exr"}});
        json envmapped = floorUnderLight();
        envmapped["envmap"] = {{"file", "bad.exr"}};
        for (const json& scene : {textured, envmapped}) {
            dir.write("scene.json", scene.dump());
            try {
                loadScene(dir.path() / "scene.json");
                FAIL() << "accepted a texel " << bad;
            } catch (const Error& e) {
                const std::string message = e.what();
                EXPECT_NE(message.find("bad.exr"), std::string::npos) << message;
                EXPECT_NE(message.find("pixel (2, 1)"), std::string::npos) << message;
                EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
            }
        }
    }
}

// k-d tree queries that find nothing: an empty store, a store whose only reservoir is far away
// or faces the other way, and a zero radius.
TEST(Stress, NeighbourQueriesWithNoNeighbour) {
    TempDir dir;
    const auto s = loadJsonScene(dir, floorUnderLight());
    uint32_t out[8];
    const NeighbourOptions options;
    ReservoirStore empty;
    empty.update(s->scene);
    EXPECT_EQ(empty.neighbours(Vec3(0.0f), Vec3(0, 0, 1), options, 1.0f, out), 0);

    ReservoirStore one(1);
    one[0] =
        StoredReservoir{.valid = true, .triangle = 0, .bary = Vec2(0.1f, 0.1f), .side = 1.0f, .W = 1.0f, .M = 1.0f};
    one.update(s->scene);
    const Vec3 p = one[0].position, n = one[0].normal;
    EXPECT_EQ(one.neighbours(p, n, options, 1.0f, out), 1);
    EXPECT_EQ(one.neighbours(p + Vec3(10, 0, 0), n, options, 1.0f, out), 0);
    EXPECT_EQ(one.neighbours(p, -n, options, 1.0f, out), 0);
    NeighbourOptions none = options;
    none.radius = 0.0f;
    EXPECT_EQ(one.neighbours(p + Vec3(1e-3f, 0, 0), n, none, 1.0f, out), 0);
    none = options;
    none.count = 0;
    EXPECT_EQ(one.neighbours(p, n, none, 1.0f, out), 0);
}

// Reservoirs with w_sum = 0 or M = 0 finish with W = 0, never NaN, alone or merged.
TEST(Stress, ReservoirsWithZeroWeightOrConfidence) {
    Reservoir<int> nothing;
    nothing.finalize();
    EXPECT_EQ(nothing.W, 0.0f);
    Reservoir<int> zeros;
    for (int i = 0; i < 4; ++i) zeros.update(i, 0.0f, 0.0f, 0.5f);
    zeros.finalize();
    EXPECT_EQ(zeros.W, 0.0f);
    EXPECT_EQ(zeros.M, 4.0f);

    auto merged = [](std::vector<ReuseCandidate<int>> inputs, auto target) {
        return spatiotemporalReuse<int>(std::span<const ReuseCandidate<int>>(inputs), 20.0f, target,
                                        [](size_t) { return 0.5f; });
    };
    const auto positive = [](int, size_t) { return 1.0f; };
    // All weights zero; all confidences zero.
    EXPECT_EQ(merged({{1, 0.0f, 4.0f, 1.0f}, {2, 0.0f, 4.0f}}, positive).W, 0.0f);
    EXPECT_EQ(merged({{1, 1.0f, 0.0f, 1.0f}, {2, 1.0f, 0.0f}}, positive).W, 0.0f);
    // A current reservoir with M = 0 and a neighbour whose target at its own sample is 0 now (e.g.
    // newly occluded): the neighbour produced s.y, so it still counts in Z (Z = 4, not 0) and W is
    // w_sum / (Z·p̂) = 4 / 4, finite. Z = 0 cannot happen once a sample is selected: the producer
    // has w > 0, hence M > 0.
    const auto onlyCurrent = [](int, size_t i) { return i == 0 ? 1.0f : 0.0f; };
    const Reservoir<int> s = merged({{1, 0.0f, 0.0f, 1.0f}, {2, 1.0f, 4.0f}}, onlyCurrent);
    EXPECT_EQ(s.y, 2);
    EXPECT_EQ(s.W, 1.0f);

    // Pairwise MIS on the same degenerate inputs: zero weights give W = 0, neighbours without
    // confidence return the current reservoir, and a neighbour whose own target is now 0 gets
    // weight 0 (no division by its p̂).
    auto pairwise = [](std::vector<ReuseCandidate<int>> inputs, auto target) {
        return pairwiseReuse<int>(std::span<const ReuseCandidate<int>>(inputs), 20.0f, target,
                                  [](size_t) { return 0.5f; });
    };
    EXPECT_EQ(pairwise({{1, 0.0f, 4.0f, 1.0f}, {2, 0.0f, 4.0f}}, positive).W, 0.0f);
    const Reservoir<int> alone = pairwise({{1, 0.5f, 4.0f, 1.0f}, {2, 1.0f, 0.0f}}, positive);
    EXPECT_EQ(alone.y, 1);
    EXPECT_EQ(alone.W, 0.5f);
    const Reservoir<int> faded = pairwise({{1, 0.0f, 0.0f, 1.0f}, {2, 1.0f, 4.0f}}, onlyCurrent);
    EXPECT_EQ(faded.W, 0.0f);
    EXPECT_TRUE(std::isfinite(faded.wSum));
}

}  // namespace
}  // namespace psdr::test
