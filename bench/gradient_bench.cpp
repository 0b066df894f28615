// The cost of differentiation against sampling: the differentiable pass (replay + tape + sweep +
// scatter) over the sampling pass (render) for a texture parameter and for vertex parameters, and
// peak memory as spp grows (per-path tapes: memory must not grow with spp); 1 → 2 thread scaling;
// the tape's cost on the renderer's own path contribution (taped + swept over primal).
#include <benchmark/benchmark.h>

#include <psdr/core/io/scene_loader.h>
#include <psdr/core/loss.h>
#include <psdr/core/parallel.h>
#include <psdr/core/resources.h>
#include <psdr/integrators/forward/forward_renderer.h>
#include <psdr/integrators/interior/interior_estimator.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>
#include <psdr/integrators/pipeline/tape_sink.h>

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
    options.terms = GradientTerms::all();
    const ad::ParamIndex k = scene.parameters().scalarIndex("box.vertices[0].x");
    const GradientRenderer renderer(scene);
    const ThreadLimit threads(int(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(renderer.derivativeImage(k, options).image.pixels().data());
}

// psdr-bench-ad's ratio on the renderer's contribution: materialContribution<float> against
// sweepGradient (the same contribution taped, seeded, swept, checked finite and visited),
// per path, over the contributing camera paths of one RIS pass (1 spp, sampled once, untimed).
void BM_ContributionRatios(benchmark::State& state) {
    const DifferentiableScene& scene = sceneFor(int(state.range(0)));
    const Camera& camera = scene.scene().cameras[0];
    const PathSampler sampler{scene.scene(), scene.tracer(), scene.lights()};
    const ContributionContext ctx{scene.scene(), scene.geometry(), scene.parameters(), camera};
    const InteriorEstimator interior(ctx);
    std::vector<PathSample> paths;
    PassStatistics count;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            const uint64_t pixel = uint64_t(y) * uint64_t(camera.width()) + uint64_t(x);
            Rng cameraRng(1, kPurposeCamera, 0, pixel, 0), lightRng(1, kPurposeLight, 0, pixel, 0);
            const Vec2 film(float(x) + cameraRng.next(), float(y) + cameraRng.next());
            PathSample path = sampler.sample(camera, film, Method::RIS, RisOptions{}, lightRng, count);
            if (interior.contributes(path)) paths.push_back(path);
        }
    ad::GradientBuffer gradient(scene.parameters().size());
    const Color adjoint(0.3f, 0.5f, 0.2f);
    double primal = 0.0, taped = 0.0;
    for (auto _ : state) {
        const double t0 = threadCpuSeconds();
        Color sum(0.0f);
        for (const PathSample& path : paths) {
            const ad::Vec3<float> f = materialContribution<float>(ctx, path);
            sum += Color(f.x, f.y, f.z);
        }
        benchmark::DoNotOptimize(sum);
        const double t1 = threadCpuSeconds();
        for (const PathSample& path : paths)
            sweepGradient(interior, path, adjoint, [&](ad::ParamIndex i, float g) { gradient.add(i, double(g)); });
        const double t2 = threadCpuSeconds();
        primal += t1 - t0;
        taped += t2 - t1;
    }
    const double n = double(state.iterations()) * double(paths.size());
    state.counters["paths"] = double(paths.size());
    state.counters["nonzero_gradient_entries"] = double(gradient.count_nonzero());  // 0: nothing was swept
    state.counters["ns_primal_per_path"] = 1e9 * primal / n;
    state.counters["ns_grad_per_path"] = 1e9 * taped / n;
    state.counters["grad_over_primal"] = taped / primal;
    state.SetLabel(kCases[state.range(0)].parameter);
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
BENCHMARK(psdr::BM_ContributionRatios)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();
