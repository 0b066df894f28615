// Least-squares fits for the scaling report: a line y = a + b·x with its R², and the log-log
// slope (the exponent p of y ∝ x^p).
#pragma once
#include <span>

namespace psdr::scaling {

struct LineFit {
    double intercept = 0.0, slope = 0.0;
    double r2 = 0.0;  // 1 − residual / total sum of squares (1 when y is constant and fitted exactly)
};

// Needs at least two distinct x.
LineFit fitLine(std::span<const double> x, std::span<const double> y);
// The slope of log y against log x (positive x and y).
double logLogSlope(std::span<const double> x, std::span<const double> y);

}  // namespace psdr::scaling
