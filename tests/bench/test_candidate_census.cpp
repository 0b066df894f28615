// The light-candidate census of psdr-bench (bench/candidate_census.h) on scenes whose fractions
// are known: every light the sampler can pick has the same power, so p_c picks each with
// probability 1/n.
#include <gtest/gtest.h>

#include "bench/candidate_census.h"
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::bench {
namespace {

using nlohmann::json;

constexpr int kPerPixel = 64;  // 8×8 pixels: 4096 candidates, a fraction's standard error < 0.008

json light(const std::string& name, double x, bool facingDown) {
    json transform = {{"translate", {x, 0.2, 1.0}}};
    if (facingDown) transform["rotate"] = {{"axis", {1, 0, 0}}, {"angle_deg", 180}};
    return {{"name", name},
            {"type", "rectangle"},
            {"size", {0.5, 0.5}},
            {"emitter", {{"radiance", {4, 4, 4}}}},
            {"transform", transform}};
}

// floorUnderLight's floor and camera (which sees only the floor, x in about [−0.3, 0.9]) under
// three equal lights at z = 1: one facing the floor above the camera's view, one facing away, and
// one facing the floor with a slab just below it that hides it from every floor point in view.
json floorUnderThreeLights() {
    json scene = test::floorUnderLight();
    scene["shapes"] = {scene["shapes"][0],
                       light("seen", 0.3, true),
                       light("away", -1.0, false),
                       light("screened", 1.6, true),
                       {{"name", "slab"},
                        {"type", "rectangle"},
                        {"size", {0.8, 0.8}},
                        {"material", "floor"},
                        {"transform", {{"translate", {1.6, 0.2, 0.98}}}}}};
    return scene;
}

CandidateCensus census(const json& scene) {
    const test::TempDir dir;
    return countCandidates(*test::differentiableScene(dir, scene, {}), kPerPixel, 7);
}

TEST(CandidateCensus, ALightFacingTheFloorInFullViewContributesEverywhere) {
    const CandidateCensus c = census(test::floorUnderLight());
    EXPECT_EQ(c.drawn, uint64_t(8 * 8 * kPerPixel));
    EXPECT_DOUBLE_EQ(c.contributingFraction(), 1.0);
    EXPECT_DOUBLE_EQ(c.visibleFraction(), 1.0);
}

TEST(CandidateCensus, ALightFacingAwayNeverContributesAndAScreenedOneIsNeverVisible) {
    const CandidateCensus c = census(floorUnderThreeLights());
    EXPECT_EQ(c.drawn, uint64_t(8 * 8 * kPerPixel));
    EXPECT_NEAR(c.contributingFraction(), 2.0 / 3.0, 0.04);  // "seen" and "screened"
    EXPECT_NEAR(c.visibleFraction(), 1.0 / 3.0, 0.04);       // "seen" only
}

// The paper's regime (docs/bench-scenes.md#paper-lighting): in each paper-lighting variant, at most
// one candidate in five lands on a light that is visible and contributes, and far fewer than in the
// scene's own lighting.
TEST(CandidateCensus, ThePaperLightingVariantsWasteMostCandidates) {
    for (const char* name : {"knot", "key", "tree", "oxalis", "painting"}) {
        const std::filesystem::path folder = test::projectData(std::string("scenes/paper/") + name);
        const json bench = readJson(folder / "bench.json");
        auto fraction = [&](Lighting lighting) {
            const auto scene = loadBenchScene(folder / bench.at(sceneField(lighting)).get<std::string>(), 32, {});
            return countCandidates(*scene, 8, 1).visibleFraction();
        };
        const double easy = fraction(Lighting::Easy), paper = fraction(Lighting::Paper);
        EXPECT_LT(paper, 0.2) << name;
        EXPECT_LT(paper, 0.5 * easy) << name;
    }
}

TEST(CandidateCensus, AnEmptyCensusHasZeroFractions) {
    const CandidateCensus c;
    EXPECT_EQ(c.contributingFraction(), 0.0);
    EXPECT_EQ(c.visibleFraction(), 0.0);
}

}  // namespace
}  // namespace psdr::bench
