// psdr-bench's measurement arithmetic (bench/equal_time.h, bench/bench_support.h): what every
// equal-time ratio in docs/benchmarks.md rests on.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bench/bench_support.h"
#include "bench/equal_time.h"

namespace psdr::bench {
namespace {

// A Monte Carlo ladder: error = c / √t at the given times.
std::vector<LadderPoint> monteCarloLadder(double c, std::initializer_list<double> times) {
    std::vector<LadderPoint> ladder;
    for (double t : times) ladder.push_back({t, c / std::sqrt(t)});
    return ladder;
}

TEST(EqualTime, RungsAreReturnedExactlyAndNotFlagged) {
    const std::vector<LadderPoint> ladder = {{0.1, 0.8}, {0.2, 0.5}, {0.4, 0.45}};
    for (const LadderPoint& p : ladder) {
        const Interpolated e = errorAtTime(ladder, p.seconds);
        EXPECT_DOUBLE_EQ(e.value, p.error);
        EXPECT_FALSE(e.extrapolated);
    }
}

TEST(EqualTime, InterpolationIsLinearInLogLog) {
    // Between rungs (0.1, 0.8) and (0.4, 0.2) the log-log line has slope −1; at the geometric
    // middle 0.2 the error is the geometric mean 0.4.
    const std::vector<LadderPoint> ladder = {{0.4, 0.2}, {0.1, 0.8}};  // unsorted on purpose
    const Interpolated e = errorAtTime(ladder, 0.2);
    EXPECT_NEAR(e.value, 0.4, 1e-12);
    EXPECT_FALSE(e.extrapolated);
    EXPECT_NEAR(errorAtTime(ladder, 0.3).value, 0.8 * 0.1 / 0.3, 1e-12);
}

TEST(EqualTime, OutsideTheLadderTheMonteCarloRateIsAssumedAndFlagged) {
    const std::vector<LadderPoint> ladder = {{0.1, 0.8}, {0.4, 0.2}};
    const Interpolated above = errorAtTime(ladder, 1.6);  // 4× the last rung: error / 2
    EXPECT_NEAR(above.value, 0.1, 1e-12);
    EXPECT_TRUE(above.extrapolated);
    const Interpolated below = errorAtTime(ladder, 0.025);  // ¼ of the first rung: error × 2
    EXPECT_NEAR(below.value, 1.6, 1e-12);
    EXPECT_TRUE(below.extrapolated);
}

TEST(EqualTime, AMonteCarloLadderIsReproducedEverywhere) {
    const std::vector<LadderPoint> ladder = monteCarloLadder(0.3, {0.05, 0.1, 0.2, 0.4});
    for (double t : {0.01, 0.05, 0.07, 0.13, 0.4, 3.0})
        EXPECT_NEAR(errorAtTime(ladder, t).value, 0.3 / std::sqrt(t), 1e-12) << t;
}

TEST(EqualTime, TimeForErrorInvertsErrorAtTime) {
    const std::vector<LadderPoint> ladder = {{0.1, 0.9}, {0.2, 0.5}, {0.5, 0.35}, {0.9, 0.2}};
    for (double t : {0.12, 0.3, 0.7}) {
        const double e = errorAtTime(ladder, t).value;
        const Interpolated back = timeForError(ladder, e);
        EXPECT_NEAR(back.value, t, 1e-12 * t);
        EXPECT_FALSE(back.extrapolated);
    }
    // Below the lowest error: the time grows as error⁻² from the last rung.
    const Interpolated far = timeForError(ladder, 0.1);
    EXPECT_NEAR(far.value, 0.9 * 4.0, 1e-12);
    EXPECT_TRUE(far.extrapolated);
}

TEST(EqualTime, EqualTimeRatioOfTwoMonteCarloMethodsIsTheirConstantsRatio) {
    // Two estimators with error c/√t on ladders that do not share a single time: their ratio at
    // any common time is c_a / c_b, which is what every "error / anchor" cell reports.
    const auto a = monteCarloLadder(0.6, {0.02, 0.05, 0.11}), b = monteCarloLadder(0.2, {0.03, 0.06, 0.12});
    EXPECT_NEAR(errorAtTime(a, 0.07).value / errorAtTime(b, 0.07).value, 3.0, 1e-12);
}

TEST(BenchSupport, UnitsFittingRoundsAndNeverReturnsZero) {
    EXPECT_EQ(unitsFitting(1.0, 0.1), 10);
    EXPECT_EQ(unitsFitting(1.0, 0.3), 3);   // 3.33
    EXPECT_EQ(unitsFitting(1.0, 0.28), 4);  // 3.57
    EXPECT_EQ(unitsFitting(0.01, 1.0), 1);
}

TEST(BenchSupport, RelativeErrorIsTheL2NormOverAllChannels) {
    Image reference(2, 1, Color(1.0f, 2.0f, 2.0f));  // ‖ref‖² = 2·9
    Image estimate = reference;
    estimate[0] = Color(1.0f, 2.0f, 5.0f);  // one channel off by 3: ‖diff‖² = 9
    EXPECT_NEAR(relativeError(estimate, reference), std::sqrt(9.0 / 18.0), 1e-12);
    EXPECT_EQ(relativeError(reference, reference), 0.0);
    EXPECT_EQ(relativeError(estimate, Image(2, 1)), 0.0);  // black reference: defined as 0
}

TEST(BenchSupport, CachedReferenceIsBuiltOnceFromTwoIndependentHalves) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "psdr_test_cached_reference";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::filesystem::path file = dir / "reference.exr";
    std::vector<uint64_t> seeds;
    auto half = [&](uint64_t seed) {
        seeds.push_back(seed);
        return Image(4, 4, Color(seeds.size() == 1 ? 0.9f : 1.1f));
    };
    const Reference built = cachedReference(file, half);
    ASSERT_EQ(seeds.size(), 2u);
    EXPECT_NE(seeds[0], seeds[1]);
    EXPECT_NEAR(built.image[5].x, 1.0f, 1e-6f);
    // The halves differ by 0.2 on a mean of 1: the mean's error is half their relative difference.
    EXPECT_NEAR(built.relativeError, 0.1, 1e-6);
    const Reference cached = cachedReference(file, half);
    EXPECT_EQ(seeds.size(), 2u) << "a cached reference must not be rendered again";
    EXPECT_NEAR(cached.relativeError, built.relativeError, 1e-12);
    EXPECT_EQ(relativeError(cached.image, built.image), 0.0);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace psdr::bench
