// threadCpuSeconds: counts this thread's work, not the time it spends waiting.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <psdr/core/resources.h>

namespace psdr {
namespace {

TEST(Resources, ThreadCpuSecondsCountsWorkNotSleep) {
    const double t0 = threadCpuSeconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double slept = threadCpuSeconds() - t0;
    EXPECT_GE(slept, 0.0);
    EXPECT_LT(slept, 0.05);  // a sleeping thread uses (almost) no CPU

    // Work until the clock has counted 0.1 s, however many other jobs share the core (the wall
    // bound only stops a clock that does not advance); a thread's CPU time never exceeds its wall time.
    const Timer wall;
    const double t1 = threadCpuSeconds();
    volatile double x = 0.0;
    double worked = 0.0;
    while (worked < 0.1 && wall.seconds() < 20.0) {
        for (int i = 0; i < 10000; ++i) x = x + std::sqrt(x + 1.0);
        worked = threadCpuSeconds() - t1;
    }
    EXPECT_GE(worked, 0.1);
    EXPECT_LE(worked, wall.seconds() + 1e-3);
}

}  // namespace
}  // namespace psdr
