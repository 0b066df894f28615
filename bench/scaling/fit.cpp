#include "bench/scaling/fit.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace psdr::scaling {

LineFit fitLine(std::span<const double> x, std::span<const double> y) {
    const double n = double(x.size());
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (x.size() != y.size() || !(sxx > 0.0)) throw std::invalid_argument("fitLine needs two distinct x");
    LineFit fit;
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
    const double residual = syy - fit.slope * sxy;
    fit.r2 = syy > 0.0 ? 1.0 - residual / syy : 1.0;
    return fit;
}

double logLogSlope(std::span<const double> x, std::span<const double> y) {
    std::vector<double> lx, ly;
    for (size_t i = 0; i < x.size(); ++i) lx.push_back(std::log(x[i])), ly.push_back(std::log(y[i]));
    return fitLine(lx, ly).slope;
}

}  // namespace psdr::scaling
