// Piecewise-constant distributions: sample frequencies and densities match the weights.
#include <gtest/gtest.h>

#include <psdr/core/distribution.h>
#include <psdr/core/rng.h>

namespace psdr {
namespace {

TEST(Distribution1D, SampleFrequenciesMatchWeights) {
    const std::vector<float> weights = {1.0f, 0.0f, 3.0f, 6.0f};
    const Distribution1D d(weights);
    EXPECT_DOUBLE_EQ(d.total(), 10.0);
    std::vector<int> counts(4, 0);
    const int n = 200000;
    Rng rng(1, 0, 0, 0, 0);
    for (int i = 0; i < n; ++i) {
        float remapped;
        const size_t k = d.sample(rng.next(), &remapped);
        ASSERT_GE(remapped, 0.0f);
        ASSERT_LT(remapped, 1.0f);
        ++counts[k];
    }
    EXPECT_EQ(counts[1], 0);  // zero weight is never chosen
    for (int k : {0, 2, 3}) {
        const double p = weights[k] / 10.0;
        EXPECT_NEAR(counts[k] / double(n), p, 5.0 * std::sqrt(p * (1 - p) / n));
    }
    EXPECT_EQ(d.sample(0.0f), 0u);
    EXPECT_EQ(d.sample(0x1.fffffep-1f), 3u);
}

TEST(Distribution2D, DensityIntegratesToOneAndMatchesSamples) {
    const int w = 8, h = 4;
    std::vector<float> weights(w * h);
    for (int i = 0; i < w * h; ++i) weights[i] = float((i * 7) % 5);
    const Distribution2D d(weights, w, h);
    double integral = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) integral += d.pdf(Vec2((x + 0.5f) / w, (y + 0.5f) / h)) / (w * h);
    EXPECT_NEAR(integral, 1.0, 1e-5);
    Rng rng(2, 0, 0, 0, 0);
    for (int i = 0; i < 1000; ++i) {
        float pdf;
        const Vec2 uv = d.sample(Vec2(rng.next(), rng.next()), &pdf);
        EXPECT_NEAR(pdf, d.pdf(uv), 1e-4f * pdf);
        EXPECT_GT(pdf, 0.0f);
    }
}

}  // namespace
}  // namespace psdr
