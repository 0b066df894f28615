// The von Mises–Fisher kernel (integrators/reparam/von_mises_fisher.h): its pdf integrates to 1
// over the sphere (Eq. 17), samples have the analytic mean cosine coth κ − 1/κ and the kernel's
// radial and azimuthal laws (Kolmogorov–Smirnov) and stay finite for extreme κ and u, the pdf is
// differentiable on the tape, and the hemisphere correction C of Appendix D (Eq. 34) has its exact
// values, matches the fraction of samples above the plane, and its table matches it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <psdr/integrators/reparam/von_mises_fisher.h>

namespace psdr {
namespace {

const float kKappas[] = {1.f, 100.f, 1000.f, 1e5f};

// Uniform in [0, 1) with 24 random bits (never 1, unlike some std::generate_canonical<float>).
float uniform(std::mt19937& rng) { return float(rng() >> 8) * 0x1p-24f; }

Vec3 randomDirection(std::mt19937& rng) {
    std::normal_distribution<float> n;
    return glm::normalize(Vec3(n(rng), n(rng), n(rng)));
}

// The direction at 1 − cos θ = d and azimuth φ around `mean`, built in double.
Vec3 directionAround(const Vec3& mean, double d, double phi) {
    Vec3 t, b;
    orthonormalBasis(mean, t, b);
    const double s = std::sqrt(d * (2 - d));
    return Vec3(glm::dvec3(t) * (s * std::cos(phi)) + glm::dvec3(b) * (s * std::sin(phi)) + glm::dvec3(mean) * (1 - d));
}

double pdf(const Vec3& mean, const Vec3& w, float kappa) {
    return vmfPdf(ad::Vec3<float>(mean), ad::Vec3<float>(w), kappa);
}

// ∫ k dω over the sphere with dω = d(1 − cos θ) dφ: Simpson in s = log(1 − cos θ) over
// [1e-12, 2] (2001 nodes, resolving the peak of width 1/κ) × 16 azimuths, plus the cap below
// 1e-12 as k(μ, μ) times its area. Evaluated on the float directions the renderer would pass.
double sphereIntegral(const Vec3& mean, float kappa) {
    constexpr int kNodes = 2001, kAzimuths = 16;
    const double s0 = std::log(1e-12), s1 = std::log(2.0), h = (s1 - s0) / (kNodes - 1);
    double total = 2 * M_PI * 1e-12 * pdf(mean, mean, kappa);
    for (int j = 0; j < kAzimuths; ++j) {
        const double phi = 2 * M_PI * (j + 0.5) / kAzimuths;
        double simpson = 0;
        for (int i = 0; i < kNodes; ++i) {
            const double d = std::exp(s0 + i * h);
            const double weight = (i == 0 || i == kNodes - 1) ? 1 : (i % 2 ? 4 : 2);
            simpson += weight * pdf(mean, directionAround(mean, d, phi), kappa) * d;  // dd = d ds
        }
        total += simpson * h / 3 * (2 * M_PI / kAzimuths);
    }
    return total;
}

TEST(VonMisesFisher, PdfIntegratesToOne) {
    std::mt19937 rng(1);
    for (const float kappa : kKappas) {
        const Vec3 mean = randomDirection(rng);
        const double integral = sphereIntegral(mean, kappa);
        std::printf("κ = %g: ∫ k dω − 1 = %.2e\n", kappa, integral - 1);
        EXPECT_NEAR(integral, 1.0, 1e-4) << "kappa " << kappa;
    }
}

// E[μ·ω] = coth κ − 1/κ, compared as E[1 − μ·ω] = 1/κ − (coth κ − 1) = 1/κ − 2/(e^{2κ} − 1) so
// that κ = 1e5 is not lost in 1 − 1e-5; tolerance 5 standard errors of the sample mean.
TEST(VonMisesFisher, SampleMeanCosine) {
    constexpr int kSamples = 200000;
    std::mt19937 rng(2);
    for (const float kappa : kKappas) {
        const Vec3 mean = randomDirection(rng);
        double sum = 0, sumSquares = 0;
        for (int i = 0; i < kSamples; ++i) {
            const Vec3 w = sampleVonMisesFisher(mean, kappa, Vec2(uniform(rng), uniform(rng)));
            const glm::dvec3 offset = glm::dvec3(w) - glm::dvec3(mean);
            const double oneMinusCosine = 0.5 * glm::dot(offset, offset);
            sum += oneMinusCosine;
            sumSquares += oneMinusCosine * oneMinusCosine;
        }
        const double sampleMean = sum / kSamples;
        const double standardError = std::sqrt((sumSquares / kSamples - sampleMean * sampleMean) / kSamples);
        const double expected = 1.0 / kappa - 2.0 / std::expm1(2.0 * kappa);
        std::printf("κ = %g: E[1 − μ·ω] %.6e, analytic %.6e, (sample − analytic)/σ = %+.2f\n", kappa, sampleMean,
                    expected, (sampleMean - expected) / standardError);
        EXPECT_NEAR(sampleMean, expected, 5 * standardError) << "kappa " << kappa;
    }
}

// The whole radial law, not only its mean: F(1 − μ·ω) = (1 − e^{−κd}) / (1 − e^{−2κ}) of the
// samples is uniform, and so is their azimuth about μ (Kolmogorov–Smirnov, 1.63/√N is the 1%
// critical value).
double kolmogorovSmirnov(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    double worst = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
        worst = std::max({worst, std::abs(values[i] - double(i) / values.size()),
                          std::abs(values[i] - double(i + 1) / values.size())});
    return worst;
}

TEST(VonMisesFisher, SamplesFollowTheKernel) {
    constexpr int kSamples = 20000;
    std::mt19937 rng(4);
    for (const float kappa : kKappas) {
        const Vec3 mean = randomDirection(rng);
        Vec3 t, b;
        orthonormalBasis(mean, t, b);
        std::vector<double> radial, azimuth;
        for (int i = 0; i < kSamples; ++i) {
            const Vec3 w = sampleVonMisesFisher(mean, kappa, Vec2(uniform(rng), uniform(rng)));
            const glm::dvec3 offset = glm::dvec3(w) - glm::dvec3(mean);
            const double d = 0.5 * glm::dot(offset, offset);
            radial.push_back(vmfRadialCdf(kappa, d));
            azimuth.push_back(
                std::atan2(glm::dot(offset, glm::dvec3(b)), glm::dot(offset, glm::dvec3(t))) / (2 * M_PI) + 0.5);
        }
        const double ksRadial = kolmogorovSmirnov(radial), ksAzimuth = kolmogorovSmirnov(azimuth);
        std::printf("κ = %g: KS radial %.4f, azimuth %.4f (1%% critical %.4f)\n", kappa, ksRadial, ksAzimuth,
                    1.63 / std::sqrt(kSamples));
        EXPECT_LT(ksRadial, 1.63 / std::sqrt(kSamples)) << kappa;
        EXPECT_LT(ksAzimuth, 1.63 / std::sqrt(kSamples)) << kappa;
    }
}

TEST(VonMisesFisher, FiniteForExtremeKappaAndUniforms) {
    const Vec3 mean = glm::normalize(Vec3(0.3f, -0.5f, 0.8f));
    for (const float kappa : {1e-6f, 1e-3f, 1.f, 1e5f, 1e7f})
        for (const float u : {0.f, 0x1p-24f, 0.5f, 1.f - 0x1p-24f})
            for (const float v : {0.f, 0.25f, 1.f - 0x1p-24f}) {
                const Vec3 w = sampleVonMisesFisher(mean, kappa, Vec2(u, v));
                ASSERT_TRUE(isFinite(w)) << kappa << " " << u << " " << v;
                EXPECT_NEAR(glm::length(w), 1.f, 1e-6f) << kappa << " " << u << " " << v;
                const double k = pdf(mean, w, kappa);
                ASSERT_TRUE(std::isfinite(k) && k >= 0) << kappa << " " << u << " " << v;
            }
}

// d k / d ω on the tape vs the closed form −κ k (ω − μ) (gradient of exp(−κ |ω − μ|²/2)).
TEST(VonMisesFisher, PdfDerivativeOnTape) {
    using ad::Real;
    const Vec3 mean = glm::normalize(Vec3(0.2f, 0.1f, 1.f));
    const float kappa = 1000.f;
    const Vec3 w = sampleVonMisesFisher(mean, kappa, Vec2(0.6f, 0.3f));
    ad::begin_path<Real>();
    const ad::Vec3<Real> wr(ad::param(w.x, 0), ad::param(w.y, 1), ad::param(w.z, 2));
    const Real k = vmfPdf(ad::Vec3<Real>(mean), wr, kappa);
    ad::backward(k, 1.f);
    for (int i = 0; i < 3; ++i) {
        const double expected = -kappa * k.val * (w[i] - mean[i]);
        EXPECT_NEAR(ad::derivative<float>(ad::ParamIndex(i)), expected, 1e-4 * std::abs(kappa * k.val)) << i;
    }
}

// C(0) = 1/2 (grazing), C(−c) = 1 − C(c), and at c = 1 the mass of the hemisphere around the mean
// 1/(1 + e^{−κ}).
TEST(VonMisesFisher, HemisphereCorrectionExactValues) {
    for (const float kappa : kKappas) {
        EXPECT_EQ(vmfHemisphereCorrection(0.f, kappa), 0.5f) << kappa;
        for (const float c : {0.01f, 0.3f, 0.9f})
            EXPECT_NEAR(vmfHemisphereCorrection(-c, kappa), 1 - vmfHemisphereCorrection(c, kappa), 1e-6) << kappa;
        EXPECT_NEAR(vmfHemisphereCorrection(1.f, kappa), 1 / (1 + std::exp(-double(kappa))), 1e-6) << kappa;
    }
}

// C(c) against the fraction of 200 000 samples with ω·n > 0 (n = +z, μ at cos c from it), within
// 5 binomial standard errors.
TEST(VonMisesFisher, HemisphereCorrectionMatchesSampling) {
    constexpr int kSamples = 200000;
    std::mt19937 rng(3);
    for (const float kappa : {1.f, 10.f, 100.f, 1000.f})
        for (const float c : {-0.2f, 0.01f, 0.05f, 0.5f}) {
            const Vec3 mean(std::sqrt(1 - c * c), 0.f, c);
            int above = 0;
            for (int i = 0; i < kSamples; ++i)
                above += sampleVonMisesFisher(mean, kappa, Vec2(uniform(rng), uniform(rng))).z > 0;
            const double fraction = double(above) / kSamples, C = vmfHemisphereCorrection(c, kappa);
            const double standardError = std::sqrt(std::max(C * (1 - C), 1e-12) / kSamples);
            std::printf("κ = %g, μ·n = %+.2f: C = %.5f, sampled %.5f\n", kappa, c, C, fraction);
            EXPECT_NEAR(fraction, C, 5 * standardError + 1e-6) << kappa << " " << c;
        }
}

// The table (1025 nodes over [−w, w]) against the direct quadrature at 2000 random c, to 2e-5, and
// its tape derivative (the cell's slope) against central differences of the direct C with
// h = w/400, to 1 % of max |dC/dc| (linear interpolation: the slope error is O(node spacing)).
TEST(VonMisesFisher, HemisphereTableMatchesDirectCorrection) {
    std::mt19937 rng(6);
    for (const float kappa : kKappas) {
        const VmfHemisphereTable table(kappa);
        const double w = std::min(1.0, 8 / std::sqrt(double(kappa))), h = w / 400;
        double worstValue = 0, worstSlope = 0, maxSlope = 0;
        for (int i = 0; i < 2000; ++i) {
            const float c = std::uniform_real_distribution<float>(-1.f, 1.f)(rng) * float(i % 2 ? w : 1.0);
            worstValue = std::max(worstValue, std::abs(double(table(c)) - vmfHemisphereCorrection(c, kappa)));
            ad::begin_path<ad::Real>();
            const ad::Real C = table(ad::param(c, 0));
            ad::backward(C, 1.f);
            const double slope =
                (vmfHemisphereCorrection(float(c + h), kappa) - vmfHemisphereCorrection(float(c - h), kappa)) / (2 * h);
            if (std::abs(c) + h >= w) continue;  // the clamp's kink at ±w
            worstSlope = std::max(worstSlope, std::abs(ad::derivative<float>(0) - slope));
            maxSlope = std::max(maxSlope, std::abs(slope));
        }
        std::printf("κ = %g: table − C ≤ %.1e, dC/dc error ≤ %.1e (max |dC/dc| %.3g)\n", kappa, worstValue, worstSlope,
                    maxSlope);
        EXPECT_LT(worstValue, 2e-5) << kappa;
        EXPECT_LT(worstSlope, 1e-2 * maxSlope) << kappa;
    }
}

// RealP lanes read the table like the scalar tape, values and slopes bit for bit.
TEST(VonMisesFisher, HemisphereTablePacketLanesEqualScalar) {
    using ad::RealP;
    constexpr int W = ad::lanes_of<RealP>;
    const VmfHemisphereTable table(1000.f);
    ad::FloatP c;
    for (int l = 0; l < W; ++l) c[l] = -0.3f + 0.6f * float(l) / W;
    ad::begin_path<RealP>();
    const RealP C = table(ad::param(c, 0));
    ad::backward(C, RealP(1.f));
    const ad::FloatP slopes = ad::derivative<ad::FloatP>(0);
    for (int l = 0; l < W; ++l) {
        ad::begin_path<ad::Real>();
        const ad::Real scalar = table(ad::param(c[l], 0));
        ad::backward(scalar, 1.f);
        ASSERT_EQ(C.val[l], scalar.val) << l;
        ASSERT_EQ(slopes[l], ad::derivative<float>(0)) << l;
    }
}

}  // namespace
}  // namespace psdr
