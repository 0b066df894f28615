// sampleBoundaries draws its samples in a coherent (Z) order when it reuses reservoirs (ReSTIR) but
// hands them over chunk by chunk in index order: what each chunk receives is exactly the samplers'
// samples 256·c, 256·c + 1, … drawn one by one, over several ordering windows, with one thread or
// two; RIS (index order throughout) likewise.
#include <gtest/gtest.h>

#include <mutex>

#include <psdr/core/parallel.h>
#include <psdr/integrators/pipeline/boundary_terms.h>
#include <psdr/integrators/pipeline/reservoir_history.h>
#include <psdr/integrators/pixel_boundary/pixel_boundary_sampler.h>
#include <psdr/integrators/secondary_boundary/secondary_boundary_sampler.h>
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

constexpr size_t kChunk = 256;
constexpr int kPixelSamples = 20000, kSecondarySamples = 30000;  // > one window (32768) in all

GradientOptions optionsForOrder(Method method) {
    GradientOptions o;
    o.method = method;
    o.spp = 1;
    o.ris.candidates = 2;
    o.showProgress = false;
    o.terms = GradientTerms{.pixel = true, .secondary = true};
    o.pixelSamples = kPixelSamples;
    o.secondarySamples = kSecondarySamples;
    return o;
}

// What matters of a sample for the sinks, and its pixel.
std::vector<float> fields(const std::optional<BoundarySample>& b) {
    if (!b) return {};
    return {float(b->pixels[0]),
            float(b->pixels[1]),
            b->radiance.x,
            b->radiance.y,
            b->radiance.z,
            b->normal.x,
            b->normal.y,
            float(b->triangle),
            b->bary.x,
            b->bary.y,
            float(b->emitterTriangle)};
}

// Per chunk, the samples drawn one by one in index order by the pass's own samplers.
std::vector<std::vector<std::vector<float>>> inIndexOrder(const DifferentiableScene& scene, const GradientOptions& o,
                                                          const ReservoirPass& reuse) {
    const Camera& camera = scene.scene().cameras[0];
    const PathSampler paths{scene.scene(), scene.tracer(), scene.lights(), reuse.previous, o.restir};
    const ShadowEdgeSampler edges(scene.scene(), scene.edges(), reuse.previousEdges, o.edgeGuide);
    const PixelBoundarySampler pixel(paths, o, camera, kPixelSamples);
    const SecondaryBoundarySampler secondary(paths, o, camera, edges, reuse.previousEdges, nullptr, kSecondarySamples);
    std::vector<std::vector<std::vector<float>>> chunks((kPixelSamples + kSecondarySamples + kChunk - 1) / kChunk);
    PassStatistics count;
    for (size_t i = 0; i < size_t(kPixelSamples + kSecondarySamples); ++i) {
        const std::optional<BoundarySample> b = i < size_t(kPixelSamples)
                                                    ? pixel.sample(uint32_t(i), count)
                                                    : secondary.sample(uint32_t(i - kPixelSamples), count);
        if (b) chunks[i / kChunk].push_back(fields(b));
    }
    return chunks;
}

std::vector<std::vector<std::vector<float>>> asVisited(const DifferentiableScene& scene, const GradientOptions& o,
                                                       const ReservoirPass& reuse) {
    std::vector<std::vector<std::vector<float>>> chunks(boundaryChunks(scene, o));
    std::mutex mutex;
    sampleBoundaries(scene, o, reuse, nullptr, [&](size_t chunk, const BoundarySample& b) {
        const std::lock_guard lock(mutex);
        chunks[chunk].push_back(fields(b));
    });
    return chunks;
}

TEST(BoundaryOrder, EachChunkReceivesItsSamplesInIndexOrder) {
    TempDir dir;
    const auto s = differentiableScene(dir, boxOverLitFloor(), {"box.translate"});
    // ReSTIR reuses the interior and edge reservoirs of a first pass.
    ReservoirHistory history = ReservoirHistory::forCamera(s->scene(), 0, 1);
    const GradientRenderer renderer(*s);
    GradientOptions first;
    first.method = Method::ReSTIR;
    first.spp = 1;
    first.showProgress = false;
    history.samplingPass(renderer, first, 0);
    history.keep(0);
    history.update(s->scene(), nullptr);
    ASSERT_GT(history.edges().validCount(), 0u);
    for (const Method method : {Method::ReSTIR, Method::RIS}) {
        GradientOptions o = optionsForOrder(method);
        o.frame = 1;
        const ReservoirPass reuse = method == Method::ReSTIR ? history.reuseOnly() : ReservoirPass{};
        const auto expected = inIndexOrder(*s, o, reuse);
        size_t nonEmpty = 0;
        for (const auto& chunk : expected) nonEmpty += !chunk.empty();
        ASSERT_GT(nonEmpty, expected.size() / 2) << "most chunks hold samples";
        for (const int threads : {1, 2}) {
            const ThreadLimit limit(threads);
            EXPECT_EQ(asVisited(*s, o, reuse), expected) << methodName(method) << ", " << threads << " threads";
        }
    }
}

}  // namespace
}  // namespace psdr::test
