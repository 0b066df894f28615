// Appendix C occluder selection (integrators/reparam/occluder_selection.h): Fig. 13 a-b (one
// tangent plane hides the other point), the pair chosen nearest in direction, a single object,
// no hits, and interpenetrating planes (Fig. 13 c-d: neither hides the other → the nearer).
#include <gtest/gtest.h>

#include <psdr/integrators/reparam/occluder_selection.h>

namespace psdr {
namespace {

AuxiliaryHit hit(Vec3 position, Vec3 normal, uint32_t object) {
    return {0, Vec2(0.0f), position, glm::normalize(normal), object};
}

const Vec3 kOrigin(0.0f);

TEST(OccluderSelection, ThePlaneThatHidesTheOtherPointIsTheOccluder) {
    // A floor far below and a small occluder half way down, both facing the origin.
    const AuxiliaryHit floor = hit({0.3f, 0.0f, -2.0f}, {0, 0, 1}, 0),
                       occluder = hit({-0.1f, 0.0f, -1.0f}, {0, 0, 1}, 1);
    EXPECT_TRUE(tangentPlaneHides(kOrigin, occluder, floor));
    EXPECT_FALSE(tangentPlaneHides(kOrigin, floor, occluder));
    const AuxiliaryHit hits[] = {floor, occluder};
    EXPECT_EQ(selectOccluder(kOrigin, hits), 1);
    const AuxiliaryHit swapped[] = {occluder, floor};
    EXPECT_EQ(selectOccluder(kOrigin, swapped), 0);
}

TEST(OccluderSelection, AFartherOccluderTiltedAwayIsStillFound) {
    // Fig. 13 b: two parallel tilted planes; the occluder point is farther from the origin than the
    // background point, yet its plane hides that point, and the background's plane hides nothing.
    const AuxiliaryHit background = hit({0.5f, 0.0f, -1.0f}, {-1, 0, 1}, 0);
    const AuxiliaryHit occluder = hit({-0.5f, 0.0f, -1.2f}, {-1, 0, 1}, 1);
    ASSERT_TRUE(tangentPlaneHides(kOrigin, occluder, background));
    ASSERT_FALSE(tangentPlaneHides(kOrigin, background, occluder));
    const AuxiliaryHit hits[] = {background, occluder};
    EXPECT_EQ(selectOccluder(kOrigin, hits), 1);
}

TEST(OccluderSelection, ThePairClosestInDirectionDecides) {
    // Two floor points and two occluder points: the occluder point next to a floor point is chosen.
    const AuxiliaryHit hits[] = {hit({-1.0f, 0.0f, -2.0f}, {0, 0, 1}, 0), hit({0.05f, 0.0f, -2.0f}, {0, 0, 1}, 0),
                                 hit({0.0f, 0.0f, -1.0f}, {0, 0, 1}, 1), hit({-0.4f, 0.0f, -1.0f}, {0, 0, 1}, 1)};
    EXPECT_EQ(selectOccluder(kOrigin, hits), 2);
}

TEST(OccluderSelection, OneObjectGivesItsNearestPointAndNoHitsGiveNone) {
    const AuxiliaryHit hits[] = {hit({0, 0, -3}, {0, 0, 1}, 4), hit({0.2f, 0, -1}, {0, 0, 1}, 4),
                                 hit({0.4f, 0, -2}, {0, 0, 1}, 4)};
    EXPECT_EQ(selectOccluder(kOrigin, hits), 1);
    EXPECT_EQ(selectOccluder(kOrigin, std::span<const AuxiliaryHit>()), -1);
}

TEST(OccluderSelection, InterpenetratingPlanesGiveTheNearerPoint) {
    // Fig. 13 c: two planes crossing between the points; neither hides the other point.
    const AuxiliaryHit a = hit({-0.2f, 0.0f, -1.0f}, {1, 0, 1}, 0), b = hit({0.2f, 0.0f, -1.1f}, {-1, 0, 1}, 1);
    ASSERT_FALSE(tangentPlaneHides(kOrigin, a, b));
    ASSERT_FALSE(tangentPlaneHides(kOrigin, b, a));
    const AuxiliaryHit hits[] = {b, a};
    EXPECT_EQ(selectOccluder(kOrigin, hits), 1);
}

}  // namespace
}  // namespace psdr
