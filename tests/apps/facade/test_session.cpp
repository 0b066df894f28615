// The facade of <psdr/psdr.h>: a scene from a file or from JSON in memory, parameters by name as
// spans, render / backward with the default options (the whole derivative, checked against
// central differences of the loss), clear errors, and ReSTIR's reservoirs carried between steps.
#include <gtest/gtest.h>

#include <cmath>
#include <psdr/psdr.h>

#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

GradientOptions quiet(Method method, int spp, uint64_t seed) {
    GradientOptions o;  // the defaults under test: no `terms`
    o.method = method;
    o.spp = spp;
    o.seed = seed;
    o.showProgress = false;
    return o;
}

TEST(Session, JsonInMemoryRendersAsTheSameSceneFromAFile) {
    TempDir dir;
    const std::string text = boxOverLitFloor().dump();
    Session fromFile = Session::fromFile(dir.write("scene.json", text), {"box.translate"});
    Session inMemory = Session::fromJson(text, {"box.translate"}, dir.path());
    const Image a = fromFile.render(quiet(Method::RIS, 2, 5));
    const Image b = inMemory.render(quiet(Method::RIS, 2, 5));
    ASSERT_EQ(a.pixels().size(), b.pixels().size());
    for (size_t i = 0; i < a.pixels().size(); ++i) ASSERT_EQ(a.pixels()[i], b.pixels()[i]) << "pixel " << i;
}

TEST(Session, MalformedJsonInMemoryIsOneLineNamingTheScene) {
    try {
        Session::fromJson("{\"camera\": ", {});
        FAIL() << "expected psdr::Error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(kInMemoryScene), std::string::npos) << what;
        EXPECT_NE(what.find("malformed JSON"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

TEST(Session, ParametersByNameAreSpansThatUpdateWrites) {
    Session session = Session::fromJson(boxOverLitFloor().dump(), {"box.translate", "floor.albedo"});
    EXPECT_EQ(session.parameterNames(), (std::vector<std::string>{"box.translate", "floor.albedo"}));
    std::span<float> t = session.parameter("box.translate");
    ASSERT_EQ(t.size(), 3u);
    EXPECT_FLOAT_EQ(t[0], 0.3f);
    EXPECT_FLOAT_EQ(t[1], 0.2f);
    EXPECT_EQ(session.parameter("floor.albedo").size(), 3u);
    EXPECT_EQ(session.parameters().size(), 6u);

    const Image before = session.render(quiet(Method::PT, 1, 3));
    t[0] = 0.1f;  // staged: the scene is unchanged until update()
    EXPECT_FLOAT_EQ(session.differentiable().parameterValues()[0], 0.3f);
    session.update();
    EXPECT_FLOAT_EQ(session.differentiable().parameterValues()[0], 0.1f);
    const Image after = session.render(quiet(Method::PT, 1, 3));
    double change = 0.0;
    for (size_t i = 0; i < before.pixels().size(); ++i) change += std::abs(before.pixels()[i].x - after.pixels()[i].x);
    EXPECT_GT(change, 0.0) << "moving the box changes the image";

    session.parameter("floor.albedo")[1] = std::nanf("");
    EXPECT_THROW(session.update(), Error);
}

// The shape of each kind's values, as the Python binding gives its arrays; their product is the
// span's size.
TEST(Session, ParameterShapesFollowTheirKind) {
    const std::vector<std::string> names = {"canvas.albedo",      "wall.albedo",      "painting.vertices",
                                            "wall.displacement",  "spot_left.rotate", "spot_left.radiance",
                                            "painting.translate", "painting.scale"};
    const Session session = Session::fromFile(PSDR_SOURCE_DIR "/data/optimize/texture_demo/painting.json", names);
    const std::vector<std::vector<size_t>> shapes = {{32, 32, 3}, {3}, {4, 3}, {4}, {1}, {3}, {3}, {3}};
    for (size_t i = 0; i < names.size(); ++i) {
        EXPECT_EQ(session.parameterShape(names[i]), shapes[i]) << names[i];
        size_t product = 1;
        for (size_t n : shapes[i]) product *= n;
        EXPECT_EQ(session.parameter(names[i]).size(), product) << names[i];
    }
    EXPECT_THROW((void)session.parameterShape("canvas.albedoo"), Error);
}

TEST(Session, AnUnknownNameListsTheSelectedOnes) {
    const Session session = Session::fromJson(boxOverLitFloor().dump(), {"box.translate"});
    try {
        (void)session.parameter("box.translat");
        FAIL() << "expected psdr::Error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("did you mean 'box.translate'"), std::string::npos) << what;
        EXPECT_NE(what.find("selected: box.translate"), std::string::npos) << what;
    }
}

TEST(Session, BackwardBeforeRenderIsAnError) {
    Session session = Session::fromJson(boxOverLitFloor().dump(), {"box.translate"});
    const Image adjoint(64, 64, Color(0.0f));
    EXPECT_THROW(session.backward(adjoint), Error);
}

// The correctness defect of issue 22 through the public API: a shape parameter with the default
// options gets every term it needs, so dL/dx agrees with central differences of the loss.
TEST(Session, ShapeGradientWithDefaultOptionsAgreesWithCentralDifferences) {
    Session session = Session::fromJson(boxOverLitFloor().dump(), {"box.translate"});
    const float x0 = session.parameter("box.translate")[0];
    const auto renderAt = [&](float dx, const GradientOptions& options) {
        session.parameter("box.translate")[0] = x0 + dx;
        session.update();
        const Image image = session.render(options);
        session.parameter("box.translate")[0] = x0;
        session.update();
        return image;
    };
    // The target is the box moved by +0.05: the loss then falls steeply towards it.
    const Image target = renderAt(0.05f, quiet(Method::PT, 4096, 7));
    const Estimate estimate = overSeeds(16, [&](uint64_t seed) {
        const GradientOptions options = quiet(Method::RIS, 64, seed);
        const LossResult loss = evaluateLoss(LossType::L2, session.render(options), target);
        return session.backward(loss.gradient, options)["box.translate"][0];
    });
    // PT's samples do not depend on θ, so the same seed gives common random numbers; h is small
    // against the box (0.2) and the target's offset, so the curvature error is far below the noise.
    // The session numbers its passes, so both sides of one difference use one fixed frame: a
    // fresh session per seed.
    const float h = 0.01f;
    const Estimate fd = overSeeds(8, [&](uint64_t seed) {
        const auto lossAt = [&](float dx) {
            Session probe = Session::fromJson(boxOverLitFloor().dump(), {"box.translate"});
            probe.parameter("box.translate")[0] = x0 + dx;
            probe.update();
            return evaluateLoss(LossType::L2, probe.render(quiet(Method::PT, 2048, seed)), target).value;
        };
        return (lossAt(h) - lossAt(-h)) / (2.0 * h);
    });
    ASSERT_GT(std::abs(fd.mean), 10.0 * fd.standardError) << "the reference must resolve the derivative";
    // Both sides are means of independent runs: 4 combined standard errors is a false alarm < 1e-4.
    EXPECT_NEAR(estimate.mean, fd.mean, 4.0 * std::hypot(estimate.standardError, fd.standardError))
        << "session: " << estimate.mean << ", fd: " << fd.mean;
}

// With an empty store a ReSTIR pass is streaming RIS bit for bit; the second pass of a session
// reuses the first one's reservoirs, so it differs from RIS at the same frame.
TEST(Session, ReSTIRReusesThePreviousStepsReservoirs) {
    Session restir = Session::fromJson(boxOverLitFloor().dump(), {"box.translate"});
    Session ris = Session::fromJson(boxOverLitFloor().dump(), {"box.translate"});
    const auto step = [](Session& s, Method method) {
        const GradientOptions options = quiet(method, 1, 11);
        const Image image = s.render(options);
        const LossResult loss = evaluateLoss(LossType::L2, image, Image(image.width(), image.height(), Color(0.1f)));
        const ParameterGradients g = s.backward(loss.gradient, options);
        EXPECT_TRUE(std::isfinite(g["box.translate"][0]));
        s.parameter("box.translate")[0] += 0.01f;
        s.update();
        return image;
    };
    const Image restir1 = step(restir, Method::ReSTIR), ris1 = step(ris, Method::RIS);
    for (size_t i = 0; i < ris1.pixels().size(); ++i) ASSERT_EQ(restir1.pixels()[i], ris1.pixels()[i]) << "pixel " << i;
    const Image restir2 = step(restir, Method::ReSTIR), ris2 = step(ris, Method::RIS);
    size_t differing = 0;
    for (size_t i = 0; i < ris2.pixels().size(); ++i) differing += restir2.pixels()[i] != ris2.pixels()[i];
    EXPECT_GT(differing, ris2.pixels().size() / 10) << "the second ReSTIR pass reuses reservoirs";
}

}  // namespace
}  // namespace psdr::test
