// Vec2/Vec3 over taped scalars: dot, cross, length, normalize, lerp against central differences
// of double references; normalize of tiny and zero vectors; glm interop as detached constants.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include <psdr/ad/ad.h>
#include "ad_test_util.h"

namespace psdr::ad {
namespace {

// Step and tolerance as in test_ops.cpp: h = 1e-6 on double references, 2e-5 relative.
constexpr double kH = 1e-6;
constexpr double kTol = 2e-5;

using D3 = std::array<double, 3>;
D3 cross_d(D3 a, D3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot_d(D3 a, D3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3<Real> v3(const std::vector<Real>& in, int k) { return {in[k], in[k + 1], in[k + 2]}; }
D3 d3(const std::vector<double>& in, int k) { return {in[k], in[k + 1], in[k + 2]}; }

const std::vector<float> kPoint = {0.3f, -1.2f, 0.7f, 2.f, 0.5f, -0.4f};

TEST(AdVector, DotCrossLengthNormalizeLerp) {
    auto J = test::ad_jacobian(
        [](const std::vector<Real>& in) {
            const Vec3<Real> a = v3(in, 0), b = v3(in, 3);
            const Vec3<Real> c = cross(a, b), n = normalize(a), l = lerp(a, b, in[0]);
            return std::vector{dot(a, b), c.x, c.y, c.z, length(b), n.x, n.y, n.z, l.x, l.y, l.z};
        },
        kPoint);
    auto F = test::fd_jacobian(
        [](const std::vector<double>& in) {
            const D3 a = d3(in, 0), b = d3(in, 3), c = cross_d(a, b);
            const double la = std::sqrt(dot_d(a, a));
            std::vector<double> r = {dot_d(a, b), c[0], c[1], c[2], std::sqrt(dot_d(b, b))};
            for (int k = 0; k < 3; ++k) r.push_back(a[k] / la);
            for (int k = 0; k < 3; ++k) r.push_back(a[k] + (b[k] - a[k]) * in[0]);
            return r;
        },
        kPoint, kH);
    EXPECT_LE(test::max_rel_error(J, F), kTol);
}

// d normalize(v) / dv = (I - n n^T) / |v|.
TEST(AdVector, NormalizeSmallVectorHasExactFiniteJacobian) {
    const float s = 1e-15f;  // |v|^2 ~ 1e-30 is still a normal float
    const std::vector<float> x = {3 * s, -4 * s, 12 * s};
    auto J = test::ad_jacobian(
        [](const std::vector<Real>& in) {
            const Vec3<Real> n = normalize(v3(in, 0));
            return std::vector{n.x, n.y, n.z};
        },
        x);
    const double len = 13e-15;
    const double n[3] = {3 / 13.0, -4 / 13.0, 12 / 13.0};
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            const double expect = ((i == j) - n[i] * n[j]) / len;
            EXPECT_TRUE(std::isfinite(J[j][i]));
            EXPECT_NEAR(J[j][i], expect, 1e-5 * 1 / len) << j << "," << i;
        }
}

// Below |v|^2 = FLT_MIN the result is the zero vector with zero derivative: finite, defined.
TEST(AdVector, NormalizeTinyAndZeroVectors) {
    for (float s : {0.f, 1e-20f, -3e-25f}) {
        std::vector<float> vals;
        auto J = test::ad_jacobian(
            [](const std::vector<Real>& in) {
                const Vec3<Real> n = normalize(v3(in, 0));
                return std::vector{n.x, n.y, n.z};
            },
            {s, 2 * s, -s}, &vals);
        for (int j = 0; j < 3; ++j) {
            EXPECT_EQ(vals[j], 0.f) << s;
            for (int i = 0; i < 3; ++i) EXPECT_EQ(J[j][i], 0.0) << s;
        }
    }
    // The float instantiation agrees.
    const Vec3<float> z = normalize(Vec3<float>(0.f, 0.f, 0.f));
    EXPECT_EQ(z.x, 0.f);
    EXPECT_EQ(z.y, 0.f);
    EXPECT_EQ(z.z, 0.f);
}

TEST(AdVector, GlmConstantsAreDetached) {
    auto& tape = Tape<float>::local();
    tape.clear();
    const Vec3<Real> a(glm::vec3(1.f, 2.f, 3.f));
    const Vec3<Real> b = cross(a, Vec3<Real>(glm::vec3(0.f, 1.f, 0.f)));
    const Real d = dot(a, b) + length(a);
    EXPECT_EQ(tape.size(), 0u);  // nothing active, nothing recorded
    EXPECT_FALSE(d.active());
    const glm::vec3 g = glm::normalize(glm::vec3(1.f, 2.f, 3.f));
    const Vec3<float> n = value(normalize(a));
    EXPECT_FLOAT_EQ(n.x, g.x);
    EXPECT_FLOAT_EQ(n.y, g.y);
    EXPECT_FLOAT_EQ(n.z, g.z);
    const Vec2<Real> uv(glm::vec2(0.25f, 0.5f));
    EXPECT_EQ(value(uv).y, 0.5f);
}

}  // namespace
}  // namespace psdr::ad
