// The cost of differentiation against sampling: the differentiable pass (replay + tape + sweep +
// scatter) over the sampling pass (render) for a texture parameter and for vertex parameters, and
// peak memory as spp grows (per-path tapes: memory must not grow with spp); 1 → 2 thread scaling.
#include <benchmark/benchmark.h>

#include "core/loss.h"
#include "core/parallel.h"
#include "core/resources.h"
#include "core/scene_loader.h"
#include "integrators/pipeline/gradient_renderer.h"

namespace psdr {
namespace {

struct Case {
    const char* scene;
    const char* parameter;
};
// 0: the painting's texture (128² RGB texels); 1: the vertices of the glTF box (a mesh the camera sees).
const Case kCases[] = {{"painting/painting.json", "canvas.albedo"}, {"gltf_box/box.json", "box.vertices"}};

DifferentiableScene& sceneFor(int index) {
    static std::unique_ptr<DifferentiableScene> scenes[2];
    if (!scenes[index])
        scenes[index] = std::make_unique<DifferentiableScene>(
            loadScene(std::string(PSDR_SOURCE_DIR) + "/data/scenes/" + kCases[index].scene),
            std::vector<std::string>{kCases[index].parameter});
    return *scenes[index];
}

void BM_DifferentiableOverSampling(benchmark::State& state) {
    const DifferentiableScene& scene = sceneFor(int(state.range(0)));
    GradientOptions options;
    options.method = Method::RIS;
    options.spp = int(state.range(1));
    options.showProgress = false;
    const GradientRenderer renderer(scene);
    double sampling = 0.0, differentiable = 0.0;
    for (auto _ : state) {
        Timer t;
        const Image image = renderer.render(options).image;
        sampling += t.seconds();
        const LossResult loss = evaluateLoss(LossType::L2, image, Image(image.width(), image.height(), Color(0.1f)));
        t.reset();
        benchmark::DoNotOptimize(renderer.backward(loss.gradient, options).gradient.data());
        differentiable += t.seconds();
    }
    state.counters["differentiable_over_sampling"] = differentiable / sampling;
    state.counters["peak_rss_mb"] = peakRssMegabytes();
    state.SetLabel(kCases[state.range(0)].parameter);
}

// 1 → 2 thread scaling of a derivative image with all terms (the glTF box's first vertex, RIS,
// 4 spp): the interior pass and the boundary samples both run in parallel chunks.
void BM_DerivativeThreads(benchmark::State& state) {
    const DifferentiableScene& scene = sceneFor(1);
    GradientOptions options;
    options.spp = 4;
    options.showProgress = false;
    options.terms = GradientTerms{true, true, true, true};
    const ad::ParamIndex k = scene.parameters().scalarIndex("box.vertices[0].x");
    const GradientRenderer renderer(scene);
    const ThreadLimit threads(int(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(renderer.derivativeImage(k, options).image.pixels().data());
}

}  // namespace
}  // namespace psdr


// Runs in this order, so peak_rss_mb after 256 spp shows any growth over 1 and 16 spp.
BENCHMARK(psdr::BM_DifferentiableOverSampling)
    ->ArgsProduct({{0, 1}, {1, 16, 256}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(psdr::BM_DerivativeThreads)->DenseRange(1, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
