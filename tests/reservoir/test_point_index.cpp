// PointIndex::nearest against a brute-force search: the k nearest points within the radius,
// closest first, ties by index (PickNeighbors, §4.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <psdr/reservoir/point_index.h>

namespace psdr {
namespace {

std::vector<uint32_t> bruteForce(const std::vector<Vec3>& points, const Vec3& q, int k, float radius) {
    std::vector<std::pair<float, uint32_t>> within;
    for (uint32_t i = 0; i < points.size(); ++i) {
        const Vec3 d = q - points[i];
        const float d2 = d.x * d.x + d.y * d.y + d.z * d.z;
        if (d2 <= radius * radius) within.emplace_back(d2, i);
    }
    std::sort(within.begin(), within.end());
    std::vector<uint32_t> out;
    for (size_t i = 0; i < within.size() && int(i) < k; ++i) out.push_back(within[i].second);
    return out;
}

void expectMatchesBruteForce(const std::vector<Vec3>& points, const std::vector<Vec3>& queries, float radius) {
    const PointIndex index(points);
    for (const int k : {1, 4, 9}) {
        for (const Vec3& q : queries) {
            uint32_t out[16];
            const int n = index.nearest(q, k, radius, out);
            EXPECT_EQ(std::vector<uint32_t>(out, out + n), bruteForce(points, q, k, radius)) << "k " << k;
        }
    }
}

TEST(PointIndex, FindsTheNearestPointsWithinTheRadius) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<Vec3> points, queries;
    for (int i = 0; i < 5000; ++i) points.emplace_back(u(rng), u(rng), 0.1f * u(rng));
    for (int i = 0; i < 300; ++i) queries.emplace_back(u(rng), u(rng), 0.1f * u(rng));
    for (const float radius : {0.01f, 0.05f, 10.0f}) expectMatchesBruteForce(points, queries, radius);
}

// Points on a grid, queried from grid points: many neighbours at exactly equal distances, and
// duplicates, which the search orders by index.
TEST(PointIndex, BreaksTiesByIndex) {
    std::vector<Vec3> points, queries;
    for (int copy = 0; copy < 2; ++copy)
        for (int y = 0; y < 30; ++y)
            for (int x = 0; x < 30; ++x) points.emplace_back(float(x) * 0.125f, float(y) * 0.25f, 0.0f);
    for (int i = 0; i < 200; i += 7) queries.push_back(points[size_t(i)] + Vec3(0.0f, 0.0f, 0.5f));
    expectMatchesBruteForce(points, queries, 1.0f);
}

TEST(PointIndex, KeepsAPointAtExactlyTheRadius) {
    const PointIndex index(std::vector<Vec3>{Vec3(0.5f, 0.0f, 0.0f), Vec3(2.0f, 0.0f, 0.0f)});
    uint32_t out[4];
    EXPECT_EQ(index.nearest(Vec3(0.0f), 4, 0.5f, out), 1);
    EXPECT_EQ(out[0], 0u);
    EXPECT_EQ(index.nearest(Vec3(0.0f), 0, 0.5f, out), 0);
    EXPECT_EQ(PointIndex().nearest(Vec3(0.0f), 4, 1.0f, out), 0);
}

}  // namespace
}  // namespace psdr
