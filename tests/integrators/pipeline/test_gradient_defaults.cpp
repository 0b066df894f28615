// Library defaults give the whole derivative: GradientOptions without `terms` estimates every term
// the parameters need. A box between a floor and its light is seen by the camera (a silhouette)
// and casts a shadow, so dL/d(translate.x) has interior, primary, pixel and secondary parts. The
// default estimate is compared with central differences of the loss itself.
#include <gtest/gtest.h>

#include <cmath>

#include <psdr/core/loss.h>
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

TEST(GradientDefaults, ShapeTranslationAgreesWithCentralDifferencesOfTheLoss) {
    TempDir dir;
    auto s = differentiableScene(dir, boxOverLitFloor(), {"box.translate"});
    const ad::ParamIndex k = s->parameters().scalarIndex("box.translate.x");
    const std::vector<float> theta = s->parameterValues();
    const auto renderAt = [&](float dx, const RenderOptions& options) {
        std::vector<float> p = theta;
        p[size_t(k)] += dx;
        s->setParameterValues(p);
        const Image image = GradientRenderer(*s).render(options).image;
        s->setParameterValues(theta);
        return image;
    };
    const auto pathTraced = [](uint64_t seed, int spp) {
        RenderOptions o;
        o.method = Method::PT;  // its samples do not depend on θ, so common random numbers hold
        o.spp = spp;
        o.seed = seed;
        o.showProgress = false;
        return o;
    };
    // The target is the box moved by +0.05: the loss then falls steeply towards it.
    const Image target = renderAt(0.05f, pathTraced(7, 4096));
    const auto lossGradient = [&](const GradientOptions& options) {
        const GradientRenderer renderer(*s);
        const LossResult loss = evaluateLoss(LossType::L2, renderer.render(options).image, target);
        return renderer.backward(loss.gradient, options).gradient[k];
    };
    const auto withSeed = [](uint64_t seed, int spp) {
        GradientOptions o;  // the defaults under test: no `terms`
        o.method = Method::RIS;
        o.spp = spp;
        o.seed = seed;
        o.showProgress = false;
        return o;
    };
    const Estimate byDefault = overSeeds(16, [&](uint64_t seed) { return lossGradient(withSeed(seed, 64)); });

    // Central differences of the loss with common random numbers; h is small against the box
    // (0.2) and the target's offset, so the curvature error is far below the noise.
    const float h = 0.01f;
    const Estimate fd = overSeeds(8, [&](uint64_t seed) {
        const auto lossAt = [&](float dx) {
            return evaluateLoss(LossType::L2, renderAt(dx, pathTraced(seed, 2048)), target).value;
        };
        return (lossAt(h) - lossAt(-h)) / (2.0 * h);
    });

    ASSERT_GT(std::abs(fd.mean), 10.0 * fd.standardError) << "the reference must resolve the derivative";
    // Both sides are means of independent runs: 4 combined standard errors is a false alarm < 1e-4.
    const double combined = std::hypot(byDefault.standardError, fd.standardError);
    EXPECT_NEAR(byDefault.mean, fd.mean, 4.0 * combined) << "default terms: " << byDefault.mean << ", fd: " << fd.mean;

    // The interior term alone (the old default) misses the boundary parts: the test can tell.
    GradientOptions interiorOnly = withSeed(100, 64);
    interiorOnly.terms = GradientTerms{.interior = true};
    const Estimate interior = overSeeds(16, [&](uint64_t seed) {
        interiorOnly.seed = seed;
        return lossGradient(interiorOnly);
    });
    EXPECT_GT(std::abs(interior.mean - fd.mean), 8.0 * std::hypot(interior.standardError, fd.standardError));
}

}  // namespace
}  // namespace psdr::test
