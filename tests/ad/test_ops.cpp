// Every taped operation against central finite differences of a double reference, plus the
// documented values and subgradients at the edges of each domain.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <psdr/ad/ad.h>
#include "ad_test_util.h"

namespace psdr::ad {
namespace {

// Step h = 1e-6 (scaled to the point's curvature where stated) on a double reference: the
// truncation error h^2 f''' / 6 and the rounding error 1e-16 / h are both far below float
// precision, so the tolerance 2e-5 relative (or absolute below 1) is set by the float AD alone.
constexpr double kH = 1e-6;
constexpr double kTol = 2e-5;

struct Unary {
    const char* name;
    Real (*ad)(Real);
    double (*ref)(double);
    std::vector<float> points;
};

TEST(AdOps, UnaryMatchCentralDifferences) {
    const Unary ops[] = {
        {"neg", [](Real x) { return -x; }, [](double x) { return -x; }, {-2.f, 0.3f}},
        {"sqrt", [](Real x) { return sqrt(x); }, [](double x) { return std::sqrt(x); }, {1e-3f, 0.25f, 3.f, 1e4f}},
        {"safe_sqrt", [](Real x) { return safe_sqrt(x); }, [](double x) { return std::sqrt(x); }, {1e-3f, 2.f}},
        {"rsqrt", [](Real x) { return rsqrt(x); }, [](double x) { return 1 / std::sqrt(x); }, {0.01f, 1.f, 7.f}},
        {"exp", [](Real x) { return exp(x); }, [](double x) { return std::exp(x); }, {-3.f, 0.f, 2.5f}},
        {"log", [](Real x) { return log(x); }, [](double x) { return std::log(x); }, {0.01f, 1.f, 40.f}},
        {"sin", [](Real x) { return sin(x); }, [](double x) { return std::sin(x); }, {-2.f, 0.f, 1.3f}},
        {"cos", [](Real x) { return cos(x); }, [](double x) { return std::cos(x); }, {-2.f, 0.f, 1.3f}},
        {"acos", [](Real x) { return acos(x); }, [](double x) { return std::acos(x); }, {-0.9f, 0.f, 0.5f, 0.99f}},
        {"abs", [](Real x) { return abs(x); }, [](double x) { return std::abs(x); }, {-1.5f, 2.f}},
        {"recip", [](Real x) { return 1.f / x; }, [](double x) { return 1 / x; }, {-0.5f, 3.f}},
        {"square", [](Real x) { return x * x; }, [](double x) { return x * x; }, {-0.5f, 3.f}},
        {"pow_c", [](Real x) { return pow(x, 2.5f); }, [](double x) { return std::pow(x, 2.5); }, {0.2f, 3.f}},
        {"exp_pow", [](Real x) { return pow(2.f, x); }, [](double x) { return std::pow(2.0, x); }, {-1.f, 3.f}},
    };
    for (const Unary& op : ops) {
        for (float x : op.points) {
            std::vector<float> v;
            auto J = test::ad_jacobian([&](const std::vector<Real>& in) { return std::vector{op.ad(in[0])}; }, {x}, &v);
            // Relative step for large arguments so that x +- h stays representable-accurate.
            const double h = kH * std::max(1.0, std::abs(double(x))) * std::min(1.0, std::abs(double(x)) + 1e-3);
            auto F =
                test::fd_jacobian([&](const std::vector<double>& in) { return std::vector{op.ref(in[0])}; }, {x}, h);
            EXPECT_LE(test::max_rel_error(J, F), kTol)
                << op.name << " at " << x << ": ad " << J[0][0] << " fd " << F[0][0];
            EXPECT_NEAR(v[0], op.ref(x), 1e-6 * std::max(1.0, std::abs(op.ref(x)))) << op.name;
        }
    }
}

struct Binary {
    const char* name;
    Real (*ad)(Real, Real);
    double (*ref)(double, double);
    std::vector<std::pair<float, float>> points;
};

TEST(AdOps, BinaryMatchCentralDifferences) {
    const Binary ops[] = {
        {"add", [](Real a, Real b) { return a + b; }, [](double a, double b) { return a + b; }, {{1.f, 2.f}}},
        {"sub", [](Real a, Real b) { return a - b; }, [](double a, double b) { return a - b; }, {{1.f, 2.f}}},
        {"mul", [](Real a, Real b) { return a * b; }, [](double a, double b) { return a * b; }, {{1.5f, -2.f}}},
        {"div",
         [](Real a, Real b) { return a / b; },
         [](double a, double b) { return a / b; },
         {{1.5f, -2.f}, {0.1f, 7.f}}},
        {"pow",
         [](Real a, Real b) { return pow(a, b); },
         [](double a, double b) { return std::pow(a, b); },
         {{1.5f, 2.2f}, {0.3f, -0.5f}}},
        {"atan2",
         [](Real a, Real b) { return atan2(a, b); },
         [](double a, double b) { return std::atan2(a, b); },
         {{1.f, 2.f}, {-0.3f, -0.7f}}},
        {"min",
         [](Real a, Real b) { return min(a, b); },
         [](double a, double b) { return std::min(a, b); },
         {{1.f, 2.f}, {3.f, -1.f}}},
        {"max",
         [](Real a, Real b) { return max(a, b); },
         [](double a, double b) { return std::max(a, b); },
         {{1.f, 2.f}, {3.f, -1.f}}},
        {"select",
         [](Real a, Real b) { return select(a > b, a * b, a - b); },
         [](double a, double b) { return a > b ? a * b : a - b; },
         {{1.f, 2.f}, {3.f, -1.f}}},
        {"compound",
         [](Real a, Real b) {
             Real r = a;
             r += b;
             r *= a;
             r -= b;
             r /= b;
             return r;
         },
         [](double a, double b) { return ((a + b) * a - b) / b; },
         {{1.f, 2.f}}},
    };
    for (const Binary& op : ops) {
        for (auto [a, b] : op.points) {
            auto J = test::ad_jacobian([&](const std::vector<Real>& in) { return std::vector{op.ad(in[0], in[1])}; },
                                       {a, b});
            auto F = test::fd_jacobian([&](const std::vector<double>& in) { return std::vector{op.ref(in[0], in[1])}; },
                                       {a, b}, kH);
            EXPECT_LE(test::max_rel_error(J, F), kTol) << op.name << " at " << a << "," << b;
        }
    }
}

TEST(AdOps, TernaryFmaAndClamp) {
    for (auto x : std::vector<std::vector<float>>{{1.5f, -2.f, 0.25f}, {0.1f, 3.f, -4.f}}) {
        auto J = test::ad_jacobian(
            [](const std::vector<Real>& in) {
                return std::vector{fma(in[0], in[1], in[2]), clamp(in[0] * 3.f, in[1], in[2] + 2.f)};
            },
            x);
        auto F = test::fd_jacobian(
            [](const std::vector<double>& in) {
                return std::vector{in[0] * in[1] + in[2], std::clamp(in[0] * 3, in[1], in[2] + 2)};
            },
            x, kH);
        EXPECT_LE(test::max_rel_error(J, F), kTol);
    }
    // fma with one, two and three active operands records one node each, always with 3 edges
    // (edges to constants point at the constant sink).
    auto& tape = Tape<float>::local();
    tape.clear();
    Real a = param(2.f, 0), b = param(3.f, 1), c = param(4.f, 2);
    const std::size_t leaves = tape.size();
    Real r1 = fma(a, Real(5.f), Real(1.f));
    EXPECT_EQ(tape.size(), leaves + 1);
    EXPECT_EQ(tape.edge_count(), 3u);
    Real r2 = fma(a, b, Real(1.f));
    EXPECT_EQ(tape.size(), leaves + 2);
    EXPECT_EQ(tape.edge_count(), 6u);
    Real r3 = fma(a, b, c);
    EXPECT_EQ(tape.size(), leaves + 3);
    EXPECT_EQ(tape.edge_count(), 9u);
    EXPECT_EQ(r1.val, 11.f);
    EXPECT_EQ(r2.val, 7.f);
    EXPECT_EQ(r3.val, 10.f);
    backward(r3, 1.f);
    EXPECT_EQ(derivative<float>(0), 3.f);
    EXPECT_EQ(derivative<float>(1), 2.f);
    EXPECT_EQ(derivative<float>(2), 1.f);
}

// Value and derivative of f at x, with x the only parameter.
template <class F>
std::pair<float, float> eval(F f, float x) {
    Tape<float>::local().clear();
    Real y = f(param(x, 0));
    backward(y, 1.f);
    return {y.val, derivative<float>(0)};
}

TEST(AdOps, SqrtNearZero) {
    // Tiny positive radicand: exact derivative 0.5/sqrt(x), large but finite.
    auto [v, d] = eval([](Real x) { return sqrt(x); }, 1e-30f);
    EXPECT_FLOAT_EQ(v, 1e-15f);
    EXPECT_NEAR(d, 0.5e15, 0.5e15 * 1e-6);
    EXPECT_TRUE(std::isfinite(d));
    // At 0 the one-sided derivative is +inf; the convention is 0 (finite, no gradient).
    std::tie(v, d) = eval([](Real x) { return sqrt(x); }, 0.f);
    EXPECT_EQ(v, 0.f);
    EXPECT_EQ(d, 0.f);
    // safe_sqrt clamps negative radicands: value 0, derivative 0.
    std::tie(v, d) = eval([](Real x) { return safe_sqrt(x); }, -1e-7f);
    EXPECT_EQ(v, 0.f);
    EXPECT_EQ(d, 0.f);
    // length of the zero vector is 0 with zero (sub)gradient instead of NaN.
    std::tie(v, d) = eval([](Real x) { return length(Vec3<Real>(x, x * 2.f, x * 3.f)); }, 0.f);
    EXPECT_EQ(v, 0.f);
    EXPECT_EQ(d, 0.f);
}

TEST(AdOps, AcosNearPlusMinusOne) {
    // Inside the domain near +-1: -1/sqrt(1-x^2), checked by central differences with a step
    // (1e-10) far below the distance to the singularity (1e-6).
    for (float x : {1.f - 1e-6f, -1.f + 1e-6f}) {
        auto [v, d] = eval([](Real t) { return acos(t); }, x);
        const double xd = x;
        const double fd = (std::acos(xd + 1e-10) - std::acos(xd - 1e-10)) / 2e-10;
        EXPECT_NEAR(d, fd, std::abs(fd) * 1e-4) << x;
        EXPECT_NEAR(v, std::acos(xd), 1e-6);
    }
    // At and beyond +-1 (rounding overshoot) the primal is clamped and the derivative is 0.
    for (float x : {1.f, -1.f, 1.0000001f, -1.0000001f}) {
        auto [v, d] = eval([](Real t) { return acos(t); }, x);
        EXPECT_TRUE(std::isfinite(v)) << x;
        EXPECT_EQ(d, 0.f) << x;
        EXPECT_FLOAT_EQ(v, x > 0 ? 0.f : float(M_PI)) << x;
    }
}

TEST(AdOps, DocumentedSubgradients) {
    EXPECT_EQ(eval([](Real x) { return abs(x); }, 0.f).second, 0.f);
    // Ties of min/max/clamp send the gradient to the first operand.
    EXPECT_EQ(eval([](Real x) { return min(x, Real(0.f)); }, 0.f).second, 1.f);
    EXPECT_EQ(eval([](Real x) { return max(x, Real(0.f)); }, 0.f).second, 1.f);
    EXPECT_EQ(eval([](Real x) { return clamp(x, Real(0.f), Real(1.f)); }, 1.f).second, 1.f);
    EXPECT_EQ(eval([](Real x) { return clamp(x, Real(0.f), Real(1.f)); }, 2.f).second, 0.f);
    EXPECT_EQ(eval([](Real x) { return floor(x * 3.f); }, 0.7f).second, 0.f);
    EXPECT_EQ(eval([](Real x) { return atan2(x, x); }, 0.f).second, 0.f);
    EXPECT_EQ(eval([](Real x) { return pow(x, 2.f); }, 0.f).second, 0.f);
    EXPECT_EQ(eval([](Real y) { return pow(Real(0.f), y); }, 2.f).second, 0.f);
}

// The untaken side of a select may have an infinite partial (1/x at 0); a zero adjoint must
// contribute exactly zero, never 0 * inf = NaN.
TEST(AdOps, UntakenBranchCannotPoisonGradient) {
    auto [v, d] = eval([](Real x) { return select(x > 0.f, 1.f / x, x * 2.f); }, 0.f);
    EXPECT_EQ(v, 0.f);
    EXPECT_EQ(d, 2.f);
}

}  // namespace
}  // namespace psdr::ad
