// Pixel-level antithetic sampling (paper §6, Yu et al. 2022): 2 or 4 camera rays mirrored about the
// pixel centre share every random number, so the part of a per-sample derivative that varies
// linearly across the pixel cancels. It pays where that variation dominates the light-sampling
// noise: a diffuse floor displaced along its normal under small lights close to it (the derivative
// of the irradiance changes a lot within one pixel, and every sample sees the same few lights).
// With ReSTIR, one shared neighbour set Q* keeps the mirrored paths correlated (Eq. 28-29).
// Variances are over independent runs; the measured numbers are printed.
#include <gtest/gtest.h>

#include <psdr/integrators/pipeline/frame_sequence.h>
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

// Mean over pixels and channels of the variance across runs of the derivative image.
double meanVariance(const std::vector<PixelStatistics>& stats, int runs) {
    double sum = 0.0;
    for (const PixelStatistics& p : stats)
        for (int c = 0; c < 3; ++c) sum += p.standardError[c] * p.standardError[c] * runs;
    return sum / (3.0 * double(stats.size()));
}

// An 8×8 view of a 2×2 floor patch under `lights` small emitters 0.3 above it.
nlohmann::json floorUnderSmallLights(int lights) {
    nlohmann::json shapes = {{{"name", "floor"}, {"type", "rectangle"}, {"size", {4, 4}}, {"material", "floor"}}};
    for (int i = 0; i < lights; ++i)
        shapes.push_back({{"name", "light" + std::to_string(i)},
                          {"type", "rectangle"},
                          {"size", {0.05, 0.05}},
                          {"emitter", {{"radiance", {200.0 + 100.0 * i, 150.0, 100.0}}}},
                          {"transform",
                           {{"translate", {-0.4 + 0.8 * (i % 2), -0.3 + 0.6 * (i / 2), 0.3}},
                            {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}});
    return {{"camera", {{"eye", {0, 0, 2}}, {"target", {0, 0, 0}}, {"fov_y_deg", 53}, {"width", 8}, {"height", 8}}},
            {"materials", {{"floor", {{"type", "diffuse"}, {"albedo", {0.5, 0.4, 0.3}}}}}},
            {"shapes", shapes}};
}

TEST(Antithetic, MirroredRaysReduceTheVarianceOfTheInteriorDerivative) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderSmallLights(1), {"floor.translate"});
    const ad::ParamIndex k = s->parameters().scalarIndex("floor.translate.z");
    const int runs = 24;
    double variance[3];
    const int groups[3] = {0, 2, 4};
    for (int g = 0; g < 3; ++g) {
        const auto stats = statisticsOverRuns(runs, 70, [&](uint64_t seed) {
            GradientOptions o;
            o.method = Method::RIS;
            o.spp = 8;
            o.antithetic = groups[g];
            o.seed = seed;
            o.showProgress = false;
            o.terms = GradientTerms{.interior = true};
            return GradientRenderer(*s).derivativeImage(k, o).image;
        });
        variance[g] = meanVariance(stats, runs);
    }
    std::printf(
        "[ measured ] interior dI/dz variance at 8 spp: independent %.4g, 2 antithetic %.4g (%.1fx lower), "
        "4 antithetic %.4g (%.1fx lower)\n",
        variance[0], variance[1], variance[0] / variance[1], variance[2], variance[0] / variance[2]);
    EXPECT_LT(variance[1], 0.5 * variance[0]);
    EXPECT_LT(variance[2], 0.5 * variance[0]);
}

// Fig. 5: independent neighbour searches at two mirrored shading points return different sets, so
// the merged reservoirs (and the light samples the pair differentiates) differ; with the shared Q*
// the pair merges the same inputs. Measured directly: how often a mirrored pair ends with the same
// light sample, on a 4-light floor after two frames filled the store. The variance of dI/dz over
// runs is printed for both (light-selection noise dominates it in this scene).
TEST(Antithetic, SharedNeighbourSetKeepsReSTIRPathsCorrelated) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderSmallLights(4), {"floor.translate"});
    GradientOptions o;
    o.method = Method::ReSTIR;
    o.spp = 8;
    o.ris.candidates = 2;
    o.antithetic = 2;
    o.restir.neighbours.count = 6;
    o.showProgress = false;
    ReservoirStore first, second;
    GradientRenderer(*s).render(o, {.next = &first});
    first.update(s->scene());
    o.frame = 1;
    GradientRenderer(*s).render(o, {.previous = &first, .next = &second});
    second.update(s->scene());
    o.frame = 2;
    const Camera& camera = s->scene().cameras[0];
    auto sameSampleFraction = [&](bool shared) {
        GradientOptions g = o;
        g.restir.shareAntitheticNeighbours = shared;
        std::vector<LightSample> y(size_t(camera.width() * camera.height() * g.spp));
        std::vector<char> lit(y.size(), 0);
        samplePaths(PathSampler{s->scene(), s->tracer(), s->lights(), &second, g.restir}, g, "test",
                    [&](int x, int yy, int k, const PathSample& path) {
                        const size_t slot = size_t(yy * camera.width() + x) * size_t(g.spp) + size_t(k);
                        y[slot] = path.y;
                        lit[slot] = path.lit;
                    });
        int pairs = 0, same = 0;
        for (size_t i = 0; i + 1 < y.size(); i += 2)
            if (lit[i] && lit[i + 1]) {
                ++pairs;
                same += y[i].triangle == y[i + 1].triangle && y[i].coords == y[i + 1].coords;
            }
        return double(same) / double(std::max(pairs, 1));
    };
    const double independent = sameSampleFraction(false), shared = sameSampleFraction(true);
    const ad::ParamIndex k = s->parameters().scalarIndex("floor.translate.z");
    auto variance = [&](bool sharedSet) {
        const auto stats = statisticsOverRuns(24, 90, [&](uint64_t seed) {
            GradientOptions g = o;
            g.frame = 0;
            g.spp = 4;
            g.seed = seed;
            g.restir.shareAntitheticNeighbours = sharedSet;
            g.terms = GradientTerms{.interior = true};
            SequenceOptions sequence;
            sequence.frames = 4;
            return derivativeSequence(*s, k, g, sequence).last;
        });
        return meanVariance(stats, 24);
    };
    std::printf(
        "[ measured ] mirrored ReSTIR pairs ending with the same light sample: independent neighbours %.1f%%, "
        "shared Q* %.1f%%; dI/dz variance over runs: independent %.4g, shared %.4g\n",
        100.0 * independent, 100.0 * shared, variance(false), variance(true));
    EXPECT_GT(shared, independent + 0.1);
}

}  // namespace
}  // namespace psdr::test
