// Same seed → bit-identical images and dL/dθ at 1 and 2 threads, for PT, RIS and ReSTIR (3
// frames): images because each pixel is summed on one thread in sample order, gradients because
// backward() adds per-tile sums in tile order (gradient_renderer.cpp) and the boundary terms
// (primary, pixel, secondary) per-chunk sums in chunk order (boundary_terms.cpp).
#include <gtest/gtest.h>

#include <cstring>

#include <psdr/core/parallel.h>
#include "stress_util.h"
#include "tests/support/scenes.h"

namespace psdr::test {
namespace {

struct Outputs {
    Image image;
    std::vector<double> gradient;
};

Outputs run(DifferentiableScene& s, Method method, int threads) {
    const ThreadLimit limit(threads);
    RenderOptions options = stressOptions(method, 2);
    SequenceOptions sequence;
    sequence.frames = method == Method::ReSTIR ? 3 : 1;
    Outputs out;
    out.image = renderSequence(s, options, sequence).last;
    const GradientRenderer renderer(s);
    const Image image = renderer.render(options).image;
    const Image target(image.width(), image.height(), Color(0.1f));
    GradientOptions gradient = options;
    gradient.terms = GradientTerms::all();
    gradient.secondarySamples = 4096;
    out.gradient = renderer.backward(evaluateLoss(LossType::L2, image, target).gradient, gradient).gradient;
    return out;
}

TEST(Determinism, ImagesAndGradientsAreBitIdenticalAtOneAndTwoThreads) {
    TempDir dir;
    writeImage(Image(8, 8, Color(0.6f, 0.5f, 0.4f)), dir.path() / "paint.exr");
    nlohmann::json scene = occludedManyLights();
    scene["camera"]["width"] = 40;  // several 16×16 tiles, some partial
    scene["camera"]["height"] = 36;
    scene["materials"]["white"]["albedo"] = {{"texture", "paint.exr"}};
    auto s = differentiableScene(dir, scene, {"white.albedo", "box.vertices", "light3.radiance", "box.translate"});
    for (Method method : {Method::PT, Method::RIS, Method::ReSTIR}) {
        SCOPED_TRACE(methodName(method));
        const Outputs one = run(*s, method, 1), two = run(*s, method, 2);
        ASSERT_EQ(one.image.pixelCount(), two.image.pixelCount());
        EXPECT_EQ(
            std::memcmp(one.image.pixels().data(), two.image.pixels().data(), one.image.pixelCount() * sizeof(Color)),
            0);
        ASSERT_EQ(one.gradient.size(), two.gradient.size());
        size_t differing = 0, nonZero = 0;
        for (size_t i = 0; i < one.gradient.size(); ++i) {
            differing += std::memcmp(&one.gradient[i], &two.gradient[i], sizeof(double)) != 0;
            nonZero += one.gradient[i] != 0.0;
        }
        EXPECT_EQ(differing, 0u);
        EXPECT_GT(nonZero, one.gradient.size() / 2);
    }
}

}  // namespace
}  // namespace psdr::test
