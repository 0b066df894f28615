// Test helpers: AD Jacobians of Real functions read back per parameter, and central finite
// differences of double reference implementations.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include <psdr/ad/ad.h>

namespace psdr::ad::test {

using Matrix = std::vector<std::vector<double>>;  // [output][input]

// J[j][i] = d out_j / d in_i by one reverse sweep per output; inputs are parameters 0..n-1.
inline Matrix ad_jacobian(const std::function<std::vector<Real>(const std::vector<Real>&)>& f,
                          const std::vector<float>& x, std::vector<float>* values = nullptr) {
    Matrix J;
    for (std::size_t j = 0;; ++j) {
        Tape<float>::local().clear();
        std::vector<Real> in;
        for (std::size_t i = 0; i < x.size(); ++i) in.push_back(param(x[i], ParamIndex(i)));
        const std::vector<Real> out = f(in);
        if (values && j == 0)
            for (const Real& o : out) values->push_back(o.val);
        if (j >= out.size()) break;
        backward(out[j], 1.f);
        std::vector<double> row;
        for (std::size_t i = 0; i < x.size(); ++i) row.push_back(derivative<float>(ParamIndex(i)));
        J.push_back(row);
    }
    return J;
}

// Central differences (f(x+h e_i) - f(x-h e_i)) / 2h of a double reference, at the float inputs.
inline Matrix fd_jacobian(const std::function<std::vector<double>(const std::vector<double>&)>& f,
                          const std::vector<float>& x, double h) {
    std::vector<double> xd(x.begin(), x.end());
    const std::size_t m = f(xd).size();
    Matrix J(m, std::vector<double>(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i) {
        std::vector<double> xp = xd, xm = xd;
        xp[i] += h;
        xm[i] -= h;
        const std::vector<double> fp = f(xp), fm = f(xm);
        for (std::size_t j = 0; j < m; ++j) J[j][i] = (fp[j] - fm[j]) / (2 * h);
    }
    return J;
}

// Largest |a - b| / max(1, |b|) over all entries.
inline double max_rel_error(const Matrix& a, const Matrix& b) {
    double e = 0;
    for (std::size_t j = 0; j < a.size(); ++j)
        for (std::size_t i = 0; i < a[j].size(); ++i)
            e = std::max(e, std::abs(a[j][i] - b[j][i]) / std::max(1.0, std::abs(b[j][i])));
    return e;
}

}  // namespace psdr::ad::test
