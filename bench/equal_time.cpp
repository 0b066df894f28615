#include "bench/equal_time.h"

#include <algorithm>
#include <cmath>

namespace psdr::bench {
namespace {

constexpr double kMonteCarloSlope = -0.5;  // d log(error) / d log(time)

// log y at log x on the piecewise-linear curve through (log x_i, log y_i), x sorted ascending;
// beyond the ends, the line of slope `outsideSlope` through the nearest point.
Interpolated interpolateLogLog(const std::vector<double>& x, const std::vector<double>& y, double at,
                               double outsideSlope) {
    const double lx = std::log(at);
    if (at <= x.front() || at >= x.back()) {
        const size_t end = at <= x.front() ? 0 : x.size() - 1;
        const bool inside = at == x[end];
        return {std::exp(std::log(y[end]) + outsideSlope * (lx - std::log(x[end]))), !inside};
    }
    const size_t hi = size_t(std::upper_bound(x.begin(), x.end(), at) - x.begin());
    const double t = (lx - std::log(x[hi - 1])) / (std::log(x[hi]) - std::log(x[hi - 1]));
    return {std::exp((1.0 - t) * std::log(y[hi - 1]) + t * std::log(y[hi])), false};
}

void sortBy(std::vector<LadderPoint>& ladder, double LadderPoint::*key) {
    std::sort(ladder.begin(), ladder.end(),
              [key](const LadderPoint& a, const LadderPoint& b) { return a.*key < b.*key; });
}

std::vector<double> column(const std::vector<LadderPoint>& ladder, double LadderPoint::*key) {
    std::vector<double> values;
    for (const LadderPoint& p : ladder) values.push_back(p.*key);
    return values;
}

}  // namespace

Interpolated errorAtTime(std::vector<LadderPoint> ladder, double seconds) {
    sortBy(ladder, &LadderPoint::seconds);
    return interpolateLogLog(column(ladder, &LadderPoint::seconds), column(ladder, &LadderPoint::error), seconds,
                             kMonteCarloSlope);
}

Interpolated timeForError(std::vector<LadderPoint> ladder, double error) {
    sortBy(ladder, &LadderPoint::error);
    return interpolateLogLog(column(ladder, &LadderPoint::error), column(ladder, &LadderPoint::seconds), error,
                             1.0 / kMonteCarloSlope);
}

}  // namespace psdr::bench
