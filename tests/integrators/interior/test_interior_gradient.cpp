// Interior derivatives (paper Eq. 13 by Eq. 15/16) where the interior term is the whole derivative:
// emitter radiance, constant albedo, texels, and the height, tilt and a vertex of an emitter
// above a floor, seen by a camera below the emitter (so nothing visible moves). Each is compared
// per pixel with a closed form (Lambert's polygon irradiance, differentiated by central differences
// in double) by a z-test on the estimate's own standard error: |z| < 5 for all 64 pixels (false
// alarm < 4e-5) and mean z² < 1.6. Also: the float instantiation reproduces the forward estimate,
// and dL/dθ from backward() equals Σ ∂L/∂I · dI/dθ from derivative images (two code paths).
#include <gtest/gtest.h>

#include <psdr/core/loss.h>
#include <psdr/core/transform.h>
#include <psdr/integrators/interior/interior_estimator.h>
#include "tests/support/analytic.h"
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

// World corners of the scene's light for a given transform and object-space corner override.
std::vector<glm::dvec3> lightPolygon(const Transform& t,
                                     std::vector<Vec3> corners = {
                                         {-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}}) {
    std::vector<glm::dvec3> world;
    // The scene's light rotates about +x; in double for the finite differences.
    const double a = glm::radians(double(t.angleDegrees));
    for (const Vec3& c : corners) {
        const glm::dvec3 p(c);
        const glm::dvec3 r(p.x, p.y * std::cos(a) - p.z * std::sin(a), p.y * std::sin(a) + p.z * std::cos(a));
        world.push_back(r + glm::dvec3(t.translate));
    }
    return world;
}

// Checks the derivative image of parameter scalar `selector` against the pixel average of
// reference(p) for each channel c (a function of the floor point and channel).
template <class Reference>
void expectDerivative(const DifferentiableScene& s, const std::string& selector, Method method, Reference reference) {
    GradientOptions options;
    options.method = method;
    options.ris.candidates = 4;
    const ad::ParamIndex k = s.parameters().scalarIndex(selector);
    const Camera& camera = s.scene().cameras[0];
    ZTest z;
    double largest = 0.0;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const PixelStatistics stats = derivativeStatistics(s, options, k, x, y, 3000);
            for (int c = 0; c < 3; ++c) {
                const double ref = pixelAverage(camera, x, y, [&](glm::dvec3 p) { return reference(p, c); });
                largest = std::max(largest, std::abs(ref));
                if (ref == 0.0 && stats.standardError[c] == 0.0) {
                    EXPECT_EQ(stats.mean[c], 0.0);
                    continue;
                }
                z.add(stats.mean[c], stats.standardError[c], ref);
            }
        }
    EXPECT_GT(largest, 0.0) << selector;
    EXPECT_LT(z.maxAbsZ, 5.0) << selector << " " << methodName(method);
    EXPECT_LT(z.meanZ2(), 1.6) << selector << " " << methodName(method);
}

const double kAlbedo[3] = {0.5, 0.4, 0.3}, kRadiance[3] = {5, 4, 3};

class InteriorGradient : public ::testing::TestWithParam<Method> {};

TEST_P(InteriorGradient, EmitterRadiance) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.radiance"});
    const Transform t = s->scene().shapes[1].mesh.transform;
    expectDerivative(*s, "light.radiance.g", GetParam(), [&](glm::dvec3 p, int c) {
        return c == 1 ? kAlbedo[1] / M_PI * lambertIrradiance(p, lightPolygon(t), 1.0) : 0.0;
    });
}

TEST_P(InteriorGradient, ConstantAlbedo) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"floor.albedo"});
    const Transform t = s->scene().shapes[1].mesh.transform;
    expectDerivative(*s, "floor.albedo.r", GetParam(), [&](glm::dvec3 p, int c) {
        return c == 0 ? 1.0 / M_PI * lambertIrradiance(p, lightPolygon(t), kRadiance[0]) : 0.0;
    });
}

TEST_P(InteriorGradient, EmitterHeight) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.translate"});
    const Transform t0 = s->scene().shapes[1].mesh.transform;
    expectDerivative(*s, "light.translate.z", GetParam(), [&](glm::dvec3 p, int c) {
        const double h = 1e-4;
        Transform up = t0, down = t0;
        up.translate.z += float(h);
        down.translate.z -= float(h);
        const double dz = double(up.translate.z) - double(down.translate.z);
        return kAlbedo[c] / M_PI *
               (lambertIrradiance(p, lightPolygon(up), kRadiance[c]) -
                lambertIrradiance(p, lightPolygon(down), kRadiance[c])) /
               dz;
    });
}

TEST_P(InteriorGradient, EmitterTilt) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.rotate"});
    const Transform t0 = s->scene().shapes[1].mesh.transform;
    expectDerivative(*s, "light.rotate", GetParam(), [&](glm::dvec3 p, int c) {
        Transform plus = t0, minus = t0;
        plus.angleDegrees += 0.01f;
        minus.angleDegrees -= 0.01f;
        const double da = double(plus.angleDegrees) - double(minus.angleDegrees);
        return kAlbedo[c] / M_PI *
               (lambertIrradiance(p, lightPolygon(plus), kRadiance[c]) -
                lambertIrradiance(p, lightPolygon(minus), kRadiance[c])) /
               da;
    });
}

TEST_P(InteriorGradient, EmitterMeshVertex) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.vertices"});
    const Transform t = s->scene().shapes[1].mesh.transform;
    // Object vertex 1 is (0.5, −0.5, 0): moving it along x keeps the quad planar.
    expectDerivative(*s, "light.vertices[1].x", GetParam(), [&](glm::dvec3 p, int c) {
        const float h = 1e-3f;
        auto corners = [&](float dx) {
            return std::vector<Vec3>{{-0.5f, -0.5f, 0}, {0.5f + dx, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
        };
        return kAlbedo[c] / M_PI *
               (lambertIrradiance(p, lightPolygon(t, corners(h)), kRadiance[c]) -
                lambertIrradiance(p, lightPolygon(t, corners(-h)), kRadiance[c])) /
               (2.0 * h);
    });
}

INSTANTIATE_TEST_SUITE_P(Methods, InteriorGradient, ::testing::Values(Method::PT, Method::RIS),
                         [](const auto& info) { return methodName(info.param); });

// The float instantiation of the material-form contribution is the forward estimate, and the
// taped one has the same value.
TEST(MaterialContribution, MatchesForwardEstimate) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.translate", "floor.albedo"});
    const Camera& camera = s->scene().cameras[0];
    const PathSampler sampler{s->scene(), s->tracer(), s->lights()};
    const ContributionContext ctx{s->scene(), s->geometry(), s->parameters(), camera};
    PassStatistics count;
    int lit = 0;
    for (int i = 0; i < 200; ++i) {
        Rng rng(3, kPurposeLight, 0, 0, uint64_t(i));
        const Vec2 film(8.0f * float(i % 17) / 17.0f, 8.0f * float(i % 13) / 13.0f);
        const PathSample path =
            sampler.sample(camera, film, i % 2 ? Method::PT : Method::RIS, RisOptions{}, rng, count);
        if (!path.hit) continue;
        lit += path.lit;
        const ad::Vec3<float> f = materialContribution<float>(ctx, path);
        ad::begin_path<ad::Real>();
        const ad::Vec3<ad::Real> g = materialContribution<ad::Real>(ctx, path);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(f[c], path.radiance()[c], 2e-5f * std::max(1.0f, path.radiance()[c])) << i;
            EXPECT_EQ(value(g[c]), f[c]) << i;
        }
    }
    EXPECT_GT(lit, 150);
}

// backward() and derivative images run one driver with two sinks (GradientSink, DerivativeSink):
// with the same samples, dL/dθ_k = Σ_q ∂L/∂I_q · dI_q/dθ_k up to summation order, for the edge
// terms (interior + boundaries) and for the reparameterised estimator.
TEST(GradientPipeline, BackwardEqualsAdjointTimesDerivativeImage) {
    TempDir dir;
    writeImage(Image(2, 2, Color(0.6f, 0.5f, 0.4f)), dir.path() / "paint.exr");
    const auto s = differentiableScene(dir, floorUnderLight({{"texture", "paint.exr"}}),
                                       {"light.translate", "floor.translate", "floor.albedo", "light.radiance"});
    for (const VisibilityMethod visibility : {VisibilityMethod::Edge, VisibilityMethod::Reparam}) {
        GradientOptions options;
        options.spp = 8;
        options.visibility = visibility;
        const GradientRenderer renderer(*s);
        const Image image = renderer.render(options).image;
        const LossResult loss = evaluateLoss(LossType::L2, image, Image(8, 8, Color(0.1f)));
        const GradientResult g = renderer.backward(loss.gradient, options);
        for (const char* selector :
             {"light.translate.z", "light.translate.x", "floor.translate.x", "floor.albedo[3].g", "light.radiance.b"}) {
            const ad::ParamIndex k = s->parameters().scalarIndex(selector);
            const Image d = renderer.derivativeImage(k, options).image;
            double dot = 0.0;
            for (size_t i = 0; i < d.pixelCount(); ++i)
                for (int c = 0; c < 3; ++c) dot += double(loss.gradient[i][c]) * d[i][c];
            EXPECT_NEAR(g.gradient[k], dot, 1e-4 * std::abs(dot) + 1e-12)
                << selector << " reparam " << (visibility == VisibilityMethod::Reparam);
            EXPECT_NE(dot, 0.0) << selector;
        }
    }
}

// The dL/dtexel vector of a 2×2 texture under PT equals central differences of the loss with
// common random numbers: PT's sampling does not depend on the texels, so the image is exactly
// linear in them for fixed samples and the differences are exact up to float rounding.
TEST(GradientPipeline, TexelGradientMatchesFiniteDifferencesOfTheLoss) {
    TempDir dir;
    Image texture(2, 2);
    texture(0, 0) = Color(0.2f, 0.5f, 0.7f);
    texture(1, 0) = Color(0.9f, 0.1f, 0.3f);
    texture(0, 1) = Color(0.4f, 0.4f, 0.4f);
    texture(1, 1) = Color(0.6f, 0.8f, 0.2f);
    writeImage(texture, dir.path() / "paint.exr");
    json scene = floorUnderLight({{"texture", "paint.exr"}});
    scene["shapes"][0]["size"] = {1.2, 1.2};  // the 2×2 texels cover the view
    auto s = differentiableScene(dir, scene, {"floor.albedo"});
    GradientOptions options;
    options.method = Method::PT;
    options.spp = 16;
    const Image target(8, 8, Color(0.05f, 0.1f, 0.02f));
    const GradientRenderer renderer(*s);
    const LossResult loss = evaluateLoss(LossType::L2, renderer.render(options).image, target);
    const std::vector<double> g = renderer.backward(loss.gradient, options).gradient;
    const std::vector<float> theta = s->parameterValues();
    ASSERT_EQ(g.size(), 12u);
    for (size_t k = 0; k < 12; ++k) {
        const float h = 0.01f;
        auto lossAt = [&](float v) {
            std::vector<float> p = theta;
            p[k] = v;
            s->setParameterValues(p);
            return evaluateLoss(LossType::L2, GradientRenderer(*s).render(options).image, target).value;
        };
        const double fd = (lossAt(theta[k] + h) - lossAt(theta[k] - h)) / (2.0 * h);
        EXPECT_NEAR(g[k], fd, 2e-3 * std::abs(fd) + 1e-9) << "texel scalar " << k;
    }
    s->setParameterValues(theta);
}

}  // namespace
}  // namespace psdr::test
