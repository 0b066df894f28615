// threadCpuSeconds: counts this thread's work, not the time it spends waiting.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/resources.h"

namespace psdr {
namespace {

TEST(Resources, ThreadCpuSecondsCountsWorkNotSleep) {
    const double t0 = threadCpuSeconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double slept = threadCpuSeconds() - t0;
    EXPECT_GE(slept, 0.0);
    EXPECT_LT(slept, 0.05);  // a sleeping thread uses (almost) no CPU

    const Timer wall;
    const double t1 = threadCpuSeconds();
    volatile double x = 0.0;
    while (wall.seconds() < 0.2) x = x + std::sqrt(x + 1.0);
    const double worked = threadCpuSeconds() - t1;
    // At most the wall time; at least a quarter of it even if other jobs share the core.
    EXPECT_LE(worked, wall.seconds() + 1e-3);
    EXPECT_GT(worked, 0.05);
}

}  // namespace
}  // namespace psdr
