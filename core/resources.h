// Wall-clock and thread CPU timing and process memory, for --stats and benchmarks.
#pragma once
#include <chrono>
#include <string>

namespace psdr {

class Timer {
public:
    Timer() : start_(std::chrono::steady_clock::now()) {}
    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
    void reset() { start_ = std::chrono::steady_clock::now(); }

private:
    std::chrono::steady_clock::time_point start_;
};

// CPU time of the calling thread in seconds: on a machine shared with other jobs, wall-clock
// intervals include the time the thread waited for a core; this does not.
double threadCpuSeconds();

// Peak resident set size of this process so far, in MiB.
double peakRssMegabytes();

// Memory the system can still give this process (MemAvailable of /proc/meminfo), in bytes;
// +infinity when unknown.
double availableMemoryBytes();

// Fails up front, with the estimate, when `what` would need more memory than is available:
// "file: field: <what> needs about X GiB, only Y GiB available".
void requireMemory(double bytes, const std::string& file, const std::string& field, const std::string& what);

}  // namespace psdr
