// Equal-time comparison from sample-count ladders: each method is run at increasing sample counts,
// giving (seconds, error) points; errors are compared at one common wall time by interpolating
// log error linearly in log time between the rungs that bracket it. Outside a method's ladder
// the Monte Carlo rate error ∝ t^(−1/2) is assumed from the nearest rung, and the result is
// flagged as extrapolated.
#pragma once
#include <vector>

namespace psdr::bench {

struct LadderPoint {
    double seconds;  // wall time per frame
    double error;    // an error that falls as t^(−1/2): relative L2, or the root of a relative MSE
};

struct Interpolated {
    double value;
    bool extrapolated;
};

// Error of a method at `seconds`, from its ladder (any order, at least one point).
Interpolated errorAtTime(std::vector<LadderPoint> ladder, double seconds);
// Time a method needs to reach `error` (the inverse of errorAtTime, same rules).
Interpolated timeForError(std::vector<LadderPoint> ladder, double error);
// error² × time at `seconds` (error from errorAtTime): the equal-time cost of a method, constant
// along a ladder whose error falls as t^(−1/2), so two methods' costs compare at any time.
Interpolated costAtTime(const std::vector<LadderPoint>& ladder, double seconds);

}  // namespace psdr::bench
