// The cost of ReSTIR's reuse machinery (issue 9, item 3): the k-d tree (PointIndex) build and its
// k-nearest query, the interior store's per-frame update (material coordinates re-evaluated on the
// current geometry + tree rebuild) and neighbour query with the normal test, the same for the edge
// store of the secondary boundary, and the merge of Algorithm 3 with a free target function (what
// the merge costs on top of the target's shadow rays). Stores are filled by real passes.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <psdr/core/io/scene_loader.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>
#include <psdr/reservoir/spatiotemporal_reuse.h>

namespace psdr {
namespace {

constexpr int kNeighbours = 4;
constexpr float kRadius = 0.05f;  // NeighbourOptions' default, in units of the scene radius

std::vector<Vec3> randomPoints(size_t n, uint64_t seed) {
    Rng rng(seed, 0, 0, 0, 0);
    std::vector<Vec3> points(n);
    for (Vec3& p : points) p = Vec3(rng.next(), rng.next(), rng.next());
    return points;
}

void BM_PointIndexBuild(benchmark::State& state) {
    const std::vector<Vec3> points = randomPoints(size_t(state.range(0)), 1);
    for (auto _ : state) benchmark::DoNotOptimize(PointIndex(points).empty());
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_PointIndexQuery(benchmark::State& state) {
    const PointIndex index(randomPoints(size_t(state.range(0)), 1));
    const std::vector<Vec3> queries = randomPoints(4096, 2);
    uint32_t out[kNeighbours];
    size_t i = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(index.nearest(queries[i++ % queries.size()], kNeighbours, kRadius, out));
    state.SetItemsProcessed(state.iterations());
}

// The Cornell box with one ReSTIR frame's interior reservoirs (128² pixels, 1 spp).
struct InteriorStore {
    DifferentiableScene scene{loadScene(std::string(PSDR_SOURCE_DIR) + "/data/scenes/cornell/cornell.json"), {}};
    ReservoirStore store;
    InteriorStore() {
        RenderOptions options;
        options.method = Method::ReSTIR;
        options.spp = 1;
        options.showProgress = false;
        GradientRenderer(scene).render(options, {.next = &store});
        store.update(scene.scene());
    }
};

const InteriorStore& interiorStore() {
    static const InteriorStore s;
    return s;
}

void BM_ReservoirStoreUpdate(benchmark::State& state) {
    const InteriorStore& s = interiorStore();
    ReservoirStore store(s.store.size());
    for (size_t i = 0; i < store.size(); ++i) store[i] = s.store[i];
    for (auto _ : state) store.update(s.scene.scene());
    state.SetItemsProcessed(state.iterations() * int64_t(store.validCount()));
}

void BM_ReservoirStoreNeighbours(benchmark::State& state) {
    const InteriorStore& s = interiorStore();
    const NeighbourOptions options;
    const float radius = s.scene.scene().bounds().radius();
    uint32_t out[kNeighbours];
    size_t i = 0;
    for (auto _ : state) {
        const StoredReservoir& r = s.store[i++ % s.store.size()];
        benchmark::DoNotOptimize(s.store.neighbours(r.position, r.normal, options, radius, out));
    }
    state.SetItemsProcessed(state.iterations());
}

// The tree scene (data/scenes/paper/tree) with one RIS secondary-boundary pass's edge reservoirs.
struct EdgeStore {
    std::unique_ptr<DifferentiableScene> scene;
    EdgeReservoirStore store;
    EdgeStore() {
        const std::string file = std::string(PSDR_SOURCE_DIR) + "/data/scenes/paper/tree/scene.json";
        if (!std::filesystem::exists(file)) return;
        scene = std::make_unique<DifferentiableScene>(loadScene(file), std::vector<std::string>{"tree.rotate"});
        GradientOptions options;
        options.spp = 1;
        options.showProgress = false;
        options.terms = GradientTerms{.secondary = true};
        GradientRenderer(*scene).derivativeImage(scene->parameters().scalarIndex("tree.rotate"), options,
                                                 {.nextEdges = &store});
    }
};

const EdgeStore* edgeStore(benchmark::State& state) {
    static const EdgeStore s;
    if (!s.scene) state.SkipWithError("data/scenes/paper/tree/scene.json is missing");
    return s.scene ? &s : nullptr;
}

void BM_EdgeReservoirStoreUpdate(benchmark::State& state) {
    const EdgeStore* s = edgeStore(state);
    if (!s) return;
    EdgeReservoirStore store(s->store.size());
    for (size_t i = 0; i < store.size(); ++i) store[i] = s->store[i];
    for (auto _ : state) store.update(s->scene->scene());
    state.SetItemsProcessed(state.iterations() * int64_t(store.validCount()));
}

void BM_EdgeReservoirStoreNeighbours(benchmark::State& state) {
    const EdgeStore* s = edgeStore(state);
    if (!s) return;
    const float radius = kRadius * s->scene->scene().bounds().radius();
    uint32_t out[kNeighbours];
    size_t i = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(
            s->store.neighbours(s->store[i++ % s->store.size()].position, kNeighbours, radius, out));
    state.SetItemsProcessed(state.iterations());
}

// Algorithm 3 over the current reservoir and k neighbours with a constant target: the merge alone.
void BM_SpatiotemporalReuseMerge(benchmark::State& state) {
    const int k = int(state.range(0));
    std::vector<ReuseCandidate<LightSample>> inputs(size_t(k + 1),
                                                    ReuseCandidate<LightSample>{LightSample{}, 0.5f, 4.0f});
    Rng rng(3, 0, 0, 0, 0);
    const auto target = [](const LightSample&, size_t) { return 1.0f; };
    for (auto _ : state)
        benchmark::DoNotOptimize(
            spatiotemporalReuse<LightSample>(inputs, 80.0f, target, [&](size_t) { return rng.next(); }).W);
    state.SetItemsProcessed(state.iterations());
}

}  // namespace
}  // namespace psdr

BENCHMARK(psdr::BM_PointIndexBuild)->RangeMultiplier(16)->Range(1 << 12, 1 << 20)->Unit(benchmark::kMillisecond);
BENCHMARK(psdr::BM_PointIndexQuery)->RangeMultiplier(16)->Range(1 << 12, 1 << 20);
BENCHMARK(psdr::BM_ReservoirStoreUpdate)->Unit(benchmark::kMillisecond);
BENCHMARK(psdr::BM_ReservoirStoreNeighbours);
BENCHMARK(psdr::BM_EdgeReservoirStoreUpdate)->Unit(benchmark::kMillisecond);
BENCHMARK(psdr::BM_EdgeReservoirStoreNeighbours);
BENCHMARK(psdr::BM_SpatiotemporalReuseMerge)->DenseRange(1, 9, 4);
BENCHMARK_MAIN();
