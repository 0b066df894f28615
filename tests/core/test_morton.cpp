// Morton codes (core/morton.h): the grid coordinates' bits interleaved (x lowest), points outside
// the box or NaN clamped to its ends.
#include <gtest/gtest.h>

#include <cmath>

#include <psdr/core/morton.h>

namespace psdr {
namespace {

TEST(Morton, InterleavesTheCoordinateBits) {
    EXPECT_EQ(spreadBits3(0x3ffu), 0x09249249u);
    EXPECT_EQ(spreadBits3(0x5u), 0x41u);
    EXPECT_EQ(spreadBits2(0xffffu), 0x55555555u);
    EXPECT_EQ(spreadBits2(0x3u), 0x5u);
    EXPECT_EQ(mortonCode(Vec2(1.5f, 0.0f)), 1u);
    EXPECT_EQ(mortonCode(Vec2(0.0f, 1.0f)), 2u);
    EXPECT_EQ(mortonCode(Vec2(3.0f, 3.0f)), 15u);
}

TEST(Morton, OrdersTheOctantsOfTheBox) {
    const Vec3 lower(-1.0f), upper(1.0f);
    EXPECT_EQ(mortonCode(lower, lower, upper), 0u);
    EXPECT_EQ(mortonCode(upper, lower, upper), 0x3fffffffu);
    // The top bits pick the octant: x, then y, then z above them.
    EXPECT_EQ(mortonCode(Vec3(0.5f, -0.5f, -0.5f), lower, upper) >> 27, 1u);
    EXPECT_EQ(mortonCode(Vec3(-0.5f, 0.5f, -0.5f), lower, upper) >> 27, 2u);
    EXPECT_EQ(mortonCode(Vec3(-0.5f, -0.5f, 0.5f), lower, upper) >> 27, 4u);
}

TEST(Morton, ClampsPointsOutsideTheBoxAndNaN) {
    const Vec3 lower(0.0f), upper(1.0f);
    EXPECT_EQ(mortonCode(Vec3(-5.0f), lower, upper), 0u);
    EXPECT_EQ(mortonCode(Vec3(5.0f), lower, upper), 0x3fffffffu);
    EXPECT_EQ(mortonCode(Vec3(std::nanf("")), lower, upper), 0u);
    EXPECT_EQ(mortonCode(Vec2(-3.0f, std::nanf(""))), 0u);
    EXPECT_EQ(mortonCode(Vec2(1e9f, 0.0f)), 0x55555555u);
}

}  // namespace
}  // namespace psdr
