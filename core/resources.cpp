#include <psdr/core/resources.h>

#include <sys/resource.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <psdr/core/error.h>

namespace psdr {

double threadCpuSeconds() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double peakRssMegabytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

double availableMemoryBytes() {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    double kib = 0.0;
    std::string unit;
    while (meminfo >> key >> kib >> unit)
        if (key == "MemAvailable:") return kib * 1024.0;
    return std::numeric_limits<double>::infinity();
}

void requireMemory(double bytes, const std::string& file, const std::string& field, const std::string& what) {
    const double available = availableMemoryBytes();
    if (bytes <= available) return;
    char message[160];
    std::snprintf(message, sizeof message, "%s needs about %.1f GiB, only %.1f GiB available", what.c_str(),
                  bytes / double(1 << 30), available / double(1 << 30));
    fail(file, field, message);
}

}  // namespace psdr
