// The sampling pass hands its per-sample choices to the differentiable pass (ReservoirPass::
// choices): backward() replaying them gives dL/dθ bit for bit equal to drawing the paths again
// (same keys, same reuse), for PT, RIS, ReSTIR with a previous store, and the reparameterised
// estimator, while tracing fewer rays; choices made for another pass context are not replayed.
#include <gtest/gtest.h>

#include <psdr/core/loss.h>
#include <psdr/integrators/pipeline/reservoir_history.h>
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

GradientOptions optionsFor(Method method, uint64_t frame) {
    GradientOptions o;
    o.method = method;
    o.spp = 2;
    o.frame = frame;
    o.ris.candidates = 4;
    o.showProgress = false;
    return o;
}

struct Backward {
    std::vector<double> gradient;
    uint64_t rays;
};

// Renders frame 1 (ReSTIR: reusing frame 0's reservoirs) and differentiates an L2 loss, with the
// sampling pass's choices handed over or not; `choicesFrame` is the frame the choices are made in.
Backward backwardOf(const DifferentiableScene& scene, GradientOptions options, bool handOver,
                    uint64_t choicesFrame = 1) {
    const GradientRenderer renderer(scene);
    ReservoirHistory history = ReservoirHistory::forCamera(scene.scene(), 0, options.spp);
    options.frame = 0;
    renderer.render(options, history.pass(0));
    history.keep(0);
    history.update(scene.scene(), nullptr);
    PathChoices choices;
    ReservoirPass pass = options.method == Method::ReSTIR ? history.reuseOnly() : ReservoirPass{};
    if (handOver) pass.choices = &choices;
    options.frame = choicesFrame;
    const Image image = renderer.render(options, pass).image;
    options.frame = 1;
    const Image target(image.width(), image.height(), Color(0.1f));
    const GradientResult g = renderer.backward(evaluateLoss(LossType::L2, image, target).gradient, options, pass);
    return {g.gradient, g.rays};
}

TEST(PathChoices, ReplayingTheSamplingPassEqualsDrawingItAgain) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.translate", "floor.albedo"});
    for (const Method method : {Method::PT, Method::RIS, Method::ReSTIR})
        for (const VisibilityMethod visibility : {VisibilityMethod::Edge, VisibilityMethod::Reparam}) {
            GradientOptions o = optionsFor(method, 1);
            o.visibility = visibility;
            const Backward drawn = backwardOf(*s, o, false), replayed = backwardOf(*s, o, true);
            const std::string what =
                methodName(method) + (visibility == VisibilityMethod::Reparam ? " reparam" : " edge");
            ASSERT_EQ(drawn.gradient.size(), replayed.gradient.size());
            for (size_t i = 0; i < drawn.gradient.size(); ++i)
                EXPECT_EQ(drawn.gradient[i], replayed.gradient[i]) << what << " " << i;
            EXPECT_LT(replayed.rays, drawn.rays) << what << ": the replay traces no camera path";
            EXPECT_NE(drawn.gradient[0], 0.0) << what;
        }
}

// Choices made in frame 2 do not belong to a frame-1 pass: backward draws its own paths.
TEST(PathChoices, ChoicesOfAnotherPassAreNotReplayed) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.translate"});
    const GradientOptions o = optionsFor(Method::ReSTIR, 1);
    const Backward own = backwardOf(*s, o, true, 1), other = backwardOf(*s, o, true, 2),
                   drawn = backwardOf(*s, o, false, 2);
    EXPECT_EQ(other.rays, drawn.rays);
    EXPECT_EQ(other.gradient, drawn.gradient);
    EXPECT_NE(own.gradient, other.gradient) << "frame 2's image gives another loss gradient";
}

}  // namespace
}  // namespace psdr::test
