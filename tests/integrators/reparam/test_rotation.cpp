// R(ω_a → ω_b) of Eq. 29 (integrators/reparam/rotation.h): maps ω_a onto ω_b, is a proper
// rotation, is exactly I with a finite derivative at ω_a = ω_b, its tape derivative matches
// central differences of the literal Eq. 29 in double, packet lanes equal the scalar tape, and
// ω_b = −ω_a gives the documented identity.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/glm.hpp>

#include <psdr/integrators/reparam/rotation.h>
#include "tests/ad/ad_test_util.h"

namespace psdr {
namespace {

using namespace psdr::ad;

// Central-difference step and tolerance of the derivative tests (as tests/ad/test_ops.cpp): the
// tape runs in float, so 2e-5 relative (to max(1, |FD|)) covers its rounding.
constexpr double kH = 1e-6;
constexpr double kTol = 2e-5;

ad::Vec3<float> randomDirection(std::mt19937& rng) {
    std::normal_distribution<float> n;
    return normalize(ad::Vec3<float>(n(rng), n(rng), n(rng)));
}

double determinant(const Rotation<float>& R) {
    const ad::Vec3<float>* r = R.row;
    return dot(r[0], cross(r[1], r[2]));
}

// Eq. 29 exactly as printed, in double: α I + [β]× + β βᵀ / (1 + α).
glm::dmat3 literalEq29(glm::dvec3 a, glm::dvec3 b) {
    const double alpha = glm::dot(a, b);
    const glm::dvec3 beta = glm::cross(a, b);
    const glm::dmat3 skew(0, beta.z, -beta.y, -beta.z, 0, beta.x, beta.y, -beta.x, 0);  // column-major
    return alpha * glm::dmat3(1.0) + skew + glm::outerProduct(beta, beta) / (1 + alpha);
}

TEST(ReparamRotation, MapsFromOntoToAndIsProper) {
    std::mt19937 rng(7);
    double worstMap = 0, worstOrtho = 0, worstDet = 0;
    for (int i = 0; i < 10000; ++i) {
        const ad::Vec3<float> a = randomDirection(rng), b = randomDirection(rng);
        if (dot(a, b) < -0.99f) continue;  // near the singular case, tested below
        const Rotation<float> R = rotationBetween(a, b);
        const ad::Vec3<float> Ra = R(a);
        worstMap = std::max(
            {worstMap, std::abs(double(Ra.x - b.x)), std::abs(double(Ra.y - b.y)), std::abs(double(Ra.z - b.z))});
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                worstOrtho = std::max(worstOrtho, std::abs(double(dot(R.row[r], R.row[c])) - (r == c)));
        worstDet = std::max(worstDet, std::abs(determinant(R) - 1));
    }
    std::printf("R·a − b: %.2e, RRᵀ − I: %.2e, det − 1: %.2e (max over 10000 pairs, α ≥ −0.99)\n", worstMap, worstOrtho,
                worstDet);
    // Float rows: the rounding of the quadratic term grows like 1/(1 + α), ~14 ulp at α = −0.99.
    EXPECT_LT(worstMap, 1e-6);
    EXPECT_LT(worstOrtho, 4e-6);
    EXPECT_LT(worstDet, 4e-6);
}

TEST(ReparamRotation, ExactIdentityAtEqualDirections) {
    std::mt19937 rng(11);
    for (int i = 0; i < 1000; ++i) {
        const ad::Vec3<float> a = randomDirection(rng);
        const Rotation<float> R = rotationBetween(a, a);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(R.row[r][c], r == c ? 1.f : 0.f);
    }
}

// ω_a constant, ω_b = normalize(p) with p's components as parameters 0..2 (how Eq. 19 builds it:
// ω_P(θ) = normalize(P(θ) − x)); outputs R·v for a fixed v.
test::Matrix tapeJacobian(ad::Vec3<float> a, ad::Vec3<float> p, ad::Vec3<float> v) {
    return test::ad_jacobian(
        [&](const std::vector<Real>& in) {
            const Rotation<Real> R = rotationBetween(ad::Vec3<Real>(a), normalize(ad::Vec3<Real>(in[0], in[1], in[2])));
            const ad::Vec3<Real> Rv = R(ad::Vec3<Real>(v));
            return std::vector{Rv.x, Rv.y, Rv.z};
        },
        {p.x, p.y, p.z});
}

test::Matrix finiteDifferences(ad::Vec3<float> a, ad::Vec3<float> p, ad::Vec3<float> v) {
    return test::fd_jacobian(
        [&](const std::vector<double>& in) {
            const glm::dvec3 Rv =
                literalEq29(glm::dvec3(a.x, a.y, a.z), glm::normalize(glm::dvec3(in[0], in[1], in[2]))) *
                glm::dvec3(v.x, v.y, v.z);
            return std::vector{Rv.x, Rv.y, Rv.z};
        },
        {p.x, p.y, p.z}, kH);
}

TEST(ReparamRotation, DerivativeMatchesCentralDifferences) {
    std::mt19937 rng(3);
    double worst = 0;
    for (int i = 0; i < 200; ++i) {
        const ad::Vec3<float> a = randomDirection(rng), v = randomDirection(rng);
        const ad::Vec3<float> p = randomDirection(rng) * 1.7f;
        if (dot(a, normalize(p)) < -0.9f) continue;
        worst = std::max(worst, test::max_rel_error(tapeJacobian(a, p, v), finiteDifferences(a, p, v)));
    }
    std::printf("tape vs central differences (h = %.0e): max rel error %.2e over random pairs\n", kH, worst);
    EXPECT_LT(worst, kTol);
}

// At ω_b = ω_a the derivative is finite and equals d(R v) = (ω_a × dω_b) × v (header comment).
TEST(ReparamRotation, DerivativeAtEqualDirections) {
    std::mt19937 rng(5);
    double worstFd = 0, worstClosedForm = 0;
    for (int i = 0; i < 200; ++i) {
        const ad::Vec3<float> p = randomDirection(rng) * 2.f, v = randomDirection(rng);
        const ad::Vec3<float> a = normalize(p);  // the primal of ω_b, bitwise
        const test::Matrix J = tapeJacobian(a, p, v);
        worstFd = std::max(worstFd, test::max_rel_error(J, finiteDifferences(a, p, v)));
        for (int k = 0; k < 3; ++k) {  // dω_b/dp_k = (e_k − a a_k) / |p|, |p| = 2
            ad::Vec3<float> e(0.f, 0.f, 0.f);
            e[k] = 1.f;
            const ad::Vec3<float> dRv = cross(cross(a, (e - a * a[k]) * 0.5f), v);
            for (int j = 0; j < 3; ++j) {
                ASSERT_TRUE(std::isfinite(J[j][k]));
                worstClosedForm = std::max(worstClosedForm, std::abs(J[j][k] - dRv[j]));
            }
        }
    }
    std::printf("at ω_a = ω_b: vs central differences %.2e, vs (ω_a × dω_b) × v %.2e\n", worstFd, worstClosedForm);
    EXPECT_LT(worstFd, kTol);
    EXPECT_LT(worstClosedForm, 1e-6);
}

// RealP (W paths in lanes): every lane's value and derivatives equal the scalar Real ones bit for
// bit (the vocabulary rounds identically, docs/ad.md).
TEST(ReparamRotation, PacketLanesEqualScalar) {
    constexpr int W = lanes_of<RealP>;
    std::mt19937 rng(19);
    const ad::Vec3<float> v = randomDirection(rng);
    ad::Vec3<float> a[W], p[W];
    ad::Vec3<FloatP> aLanes, pLanes;
    for (int l = 0; l < W; ++l) {
        a[l] = randomDirection(rng);
        p[l] = randomDirection(rng) * 1.3f;
        for (int k = 0; k < 3; ++k) aLanes[k][l] = a[l][k], pLanes[k][l] = p[l][k];
    }
    begin_path<RealP>();
    const ad::Vec3<RealP> from(RealP(aLanes.x), RealP(aLanes.y), RealP(aLanes.z));
    const ad::Vec3<RealP> to = normalize(ad::Vec3<RealP>(param(pLanes.x, 0), param(pLanes.y, 1), param(pLanes.z, 2)));
    const RealP Rvy = rotationBetween(from, to)(ad::Vec3<RealP>(RealP(v.x), RealP(v.y), RealP(v.z))).y;
    backward(Rvy, RealP(1.f));
    const FloatP d[3] = {derivative<FloatP>(0), derivative<FloatP>(1), derivative<FloatP>(2)};
    for (int l = 0; l < W; ++l) {
        ASSERT_EQ(Rvy.val[l], rotationBetween(a[l], normalize(p[l]))(v).y) << l;
        const test::Matrix J = tapeJacobian(a[l], p[l], v);
        for (int k = 0; k < 3; ++k) ASSERT_EQ(float(J[1][k]), d[k][l]) << l << " " << k;
    }
}

// ω_b = −ω_a: no unique rotation; the guarded formula returns exactly I with finite derivatives
// (documented as not mapping ω_a onto ω_b).
TEST(ReparamRotation, AntipodalCaseIsFiniteIdentity) {
    std::mt19937 rng(13);
    for (int i = 0; i < 100; ++i) {
        const ad::Vec3<float> a = randomDirection(rng), v = randomDirection(rng);
        const Rotation<float> R = rotationBetween(a, -a);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(R.row[r][c], r == c ? 1.f : 0.f);
        for (const auto& row : tapeJacobian(a, -a * 2.f, v))
            for (double d : row) ASSERT_TRUE(std::isfinite(d));
    }
}

// Just off the antipode, at angle π − ε, the map stays accurate to ~2e-7/ε (1 + α from |a + b|²).
TEST(ReparamRotation, AccuracyNearTheAntipode) {
    std::mt19937 rng(17);
    for (const float angleFromAntipode : {1e-1f, 1e-2f}) {
        double worst = 0;
        for (int i = 0; i < 1000; ++i) {
            const ad::Vec3<float> a = randomDirection(rng);
            const ad::Vec3<float> t = normalize(cross(a, randomDirection(rng)));
            const ad::Vec3<float> b = -a * std::cos(angleFromAntipode) + t * std::sin(angleFromAntipode);
            const ad::Vec3<float> Ra = rotationBetween(a, b)(a);
            worst = std::max(worst, double(length(Ra - b)));
        }
        std::printf("π − %.0e rad from the antipode: |R·a − b| ≤ %.2e\n", angleFromAntipode, worst);
        EXPECT_LT(worst, 4e-7 / angleFromAntipode);  // float rounding over 1 + α ≈ ε²/2
    }
}

}  // namespace
}  // namespace psdr
