// Wall-clock timing and process memory, for --stats and benchmarks.
#pragma once
#include <chrono>

namespace psdr {

class Timer {
public:
    Timer() : start_(std::chrono::steady_clock::now()) {}
    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
    void reset() { start_ = std::chrono::steady_clock::now(); }

private:
    std::chrono::steady_clock::time_point start_;
};

// Peak resident set size of this process so far, in MiB.
double peakRssMegabytes();

}  // namespace psdr
