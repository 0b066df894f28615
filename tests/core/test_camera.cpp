// The camera convention of the scene contract, and the inverse projection.
#include <gtest/gtest.h>

#include <psdr/core/camera.h>

namespace psdr {
namespace {

TEST(Camera, FollowsContractConvention) {
    const Camera camera(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 1, 0), 40.0f, 64, 32);
    const Vec3 centre = camera.direction(32.0f, 16.0f);
    EXPECT_NEAR(centre.z, -1.0f, 1e-6f);
    // Top-left film corner (0, 0): left (−x) and up (+y), at the stated tangent.
    const Vec3 corner = camera.direction(0.0f, 0.0f);
    const float t = std::tan(glm::radians(20.0f));
    EXPECT_NEAR(corner.x / -corner.z, -t * 2.0f, 1e-5f);  // W/H = 2
    EXPECT_NEAR(corner.y / -corner.z, t, 1e-5f);
    EXPECT_EQ(camera.right(), Vec3(1, 0, 0));
    EXPECT_EQ(camera.up(), Vec3(0, 1, 0));
}

TEST(Camera, ProjectInvertsDirection) {
    const Camera camera(Vec3(1, 2, 3), Vec3(-1, 0, 0.5f), Vec3(0, 0, 1), 55.0f, 40, 30);
    for (float sx : {0.0f, 7.3f, 20.0f, 39.9f})
        for (float sy : {0.0f, 11.1f, 29.5f}) {
            const Vec3 p = camera.eye() + 4.2f * camera.direction(sx, sy);
            const auto s = camera.project(p);
            ASSERT_TRUE(s.has_value());
            EXPECT_NEAR(s->x, sx, 1e-3f);
            EXPECT_NEAR(s->y, sy, 1e-3f);
        }
    EXPECT_FALSE(camera.project(camera.eye() - camera.forward()).has_value());
}

}  // namespace
}  // namespace psdr
