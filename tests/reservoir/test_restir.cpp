// ReSTIR (Algorithms 3-4): with an empty store it is streaming RIS bit for bit; forward frames are
// unbiased against Lambert's closed form and against PT on an occluded many-light scene; stored
// reservoirs follow moving geometry; neighbours across a crease are rejected by their normals; and
// interior derivatives with reuse agree with the closed form. Statistical checks compare the mean
// of F frames over R independent runs (frames within a run are correlated, runs are not) with a
// per-pixel z-test: |z| < 5 on every pixel and mean z² < 1.6 (as in test_direct_lighting).
#include <gtest/gtest.h>

#include <random>

#include <psdr/reservoir/spatiotemporal_reuse.h>

#include <psdr/integrators/pipeline/frame_sequence.h>
#include "tests/support/analytic.h"
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

RenderOptions restirOptions(int spp = 2) {
    RenderOptions o;
    o.method = Method::ReSTIR;
    o.spp = spp;
    o.ris.candidates = 2;  // few candidates, so reuse carries most of the weight
    o.showProgress = false;
    return o;
}

// Mean of `frames` ReSTIR frames over 40 runs against PT at 64 spp over 40 runs: per-pixel z-test.
void expectAgreesWithPT(DifferentiableScene& s, const RenderOptions& restir, int frames, uint64_t seed0) {
    SequenceOptions sequence;
    sequence.frames = frames;
    const auto reused = statisticsOverRuns(40, seed0, [&](uint64_t seed) {
        RenderOptions o = restir;
        o.seed = seed;
        return renderSequence(s, o, sequence).mean;
    });
    const auto pt = statisticsOverRuns(40, seed0 + 1000, [&](uint64_t seed) {
        RenderOptions o;
        o.method = Method::PT;
        o.spp = 64;
        o.seed = seed;
        o.showProgress = false;
        return GradientRenderer(s).render(o).image;
    });
    ZTest z;
    double errorReused = 0.0, errorPT = 0.0;
    for (size_t i = 0; i < reused.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            z.add(reused[i].mean[c], std::hypot(reused[i].standardError[c], pt[i].standardError[c]), pt[i].mean[c]);
            errorReused += reused[i].standardError[c];
            errorPT += pt[i].standardError[c];
        }
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 1.6);
    std::printf(
        "[ measured ] mean per-pixel standard error of one run: ReSTIR (%d frames x %d spp, M=%d) %.4g, PT (64 spp) "
        "%.4g\n",
        frames, restir.spp, restir.ris.candidates, errorReused / (3.0 * reused.size()), errorPT / (3.0 * pt.size()));
}

// Algorithm 3's Z counts the input that produced s.y even when p̂ on the current geometry says it
// could not have (its shading point no longer sees the light after an occluder moved): that input
// made s.y in its own domain. Dropping it from Z but not its weight from w_sum scaled W by
// (Z + M_j)/Z: fireflies behind a moving shadow (measured: max pixel 5.6 vs 0.34 without motion).
TEST(Restir, ZCountsTheInputThatProducedTheSample) {
    const ReuseCandidate<int> inputs[2] = {{0, 0.0f, 4.0f, 0.0f}, {7, 1.0f, 4.0f}};  // current found nothing
    auto target = [](int y, size_t i) { return y == 7 && i == 0 ? 2.0f : 0.0f; };    // neighbour 1 now occluded
    const Reservoir<int> s =
        spatiotemporalReuse<int>(std::span(inputs, 2), 100.0f, target, [](size_t) { return 0.5f; });
    ASSERT_EQ(s.y, 7);
    // w_sum = p̂(7; p0)·W·M = 8, Z = 4 + 4: W = 8 / (8 · 2).
    EXPECT_FLOAT_EQ(s.W, 0.5f);
}

// Reuse on a discrete domain x ∈ {0..7}: the current input and three neighbours run streaming RIS
// (uniform candidates) on their own targets p̂_i, which vanish where others do not; f = p̂_0·h.
// E[f(s.y)·s.W] must be Σ_x f(x) for both weightings (the domains are exact here).
struct DiscreteReuse {
    static constexpr int kValues = 8;
    static constexpr float kTargets[4][kValues] = {{1, 2, 0.5f, 3, 0, 1, 4, 0.2f},
                                                   {2, 0, 1, 3, 1, 0.1f, 4, 0},
                                                   {0.05f, 1, 1, 0, 2, 2, 0.5f, 1},
                                                   {1, 1, 1, 1, 1, 1, 1, 1}};
    static constexpr float kH[kValues] = {1, 0.5f, 2, 1, 3, 1, 0.7f, 1.5f};
    static float f(int x) { return kTargets[0][x] * kH[x]; }

    // Mean and variance of f(s.y)·s.W over `trials`.
    static std::pair<double, double> estimate(ReuseWeights weights, int trials) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
        auto ris = [&](int input, int candidates) {
            Reservoir<int> r;
            for (int k = 0; k < candidates; ++k) {
                const int x = std::min(int(uniform(rng) * kValues), kValues - 1);
                const float target = kTargets[input][x];
                r.update(x, target * kValues, target, uniform(rng));  // w = p̂ / (1/8)
            }
            r.finalize();
            return r;
        };
        double sum = 0.0, sum2 = 0.0;
        for (int t = 0; t < trials; ++t) {
            ReuseCandidate<int> inputs[4];
            const Reservoir<int> current = ris(0, 2);
            inputs[0] = {current.y, current.W, current.M, current.targetY};
            for (int i = 1; i < 4; ++i) {
                const Reservoir<int> r = ris(i, 6);
                inputs[i] = {r.y, r.W, r.M};
            }
            float u[4];
            for (float& v : u) v = uniform(rng);
            const auto target = [](int y, size_t i) { return kTargets[i][y]; };
            const Reservoir<int> s = reuseReservoirs<int>(weights, std::span<const ReuseCandidate<int>>(inputs, 4),
                                                          100.0f, target, [&](size_t i) { return u[i]; });
            const double e = s.W > 0.0f ? double(f(s.y)) * s.W : 0.0;
            sum += e;
            sum2 += e * e;
        }
        const double mean = sum / trials;
        return {mean, sum2 / trials - mean * mean};
    }
};

TEST(Restir, BothReuseWeightingsAreUnbiasedAcrossDifferentDomains) {
    double exact = 0.0;
    for (int x = 0; x < DiscreteReuse::kValues; ++x) exact += DiscreteReuse::f(x);
    constexpr int kTrials = 200000;
    for (ReuseWeights weights : {ReuseWeights::Algorithm3, ReuseWeights::Pairwise}) {
        const auto [mean, variance] = DiscreteReuse::estimate(weights, kTrials);
        const double z = (mean - exact) / std::sqrt(variance / kTrials);
        std::printf("[ measured ] %s: mean %.5f (exact %.5f, z = %.2f), variance %.4f\n",
                    weights == ReuseWeights::Pairwise ? "pairwise" : "Algorithm 3", mean, exact, z, variance);
        EXPECT_LT(std::abs(z), 4.0);
    }
}

// When every input shares one domain (same p̂, all positive), pairwise MIS is the confidence-
// weighted balance heuristic, which is exactly Algorithm 3's weighting: same sample, same W.
TEST(Restir, PairwiseReuseOnACommonDomainIsAlgorithm3) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> uniform(0.1f, 2.0f);
    for (int trial = 0; trial < 100; ++trial) {
        float p[5];
        for (float& v : p) v = uniform(rng);
        const auto target = [&](int y, size_t) { return p[y]; };
        ReuseCandidate<int> inputs[5];
        for (int i = 0; i < 5; ++i) inputs[i] = {i, uniform(rng), 2.0f + float(i), i == 0 ? p[0] : -1.0f};
        const float u = uniform(rng) / 2.0f;
        const auto pick = [&](size_t) { return u; };
        const std::span<const ReuseCandidate<int>> span(inputs, 5);
        const Reservoir<int> a = spatiotemporalReuse<int>(span, 100.0f, target, pick);
        const Reservoir<int> b = pairwiseReuse<int>(span, 100.0f, target, pick);
        EXPECT_EQ(a.y, b.y);
        EXPECT_NEAR(a.W, b.W, 1e-5f * a.W);
        EXPECT_EQ(a.M, b.M);
    }
}

// A neighbour made where its sample was barely lit (p̂_1(y) = 0.001, so W = 1000) that the current
// point sees fully (p̂_0 = 1): Algorithm 3 weights it by p̂_0·W·M and returns W ≈ 500, a firefly;
// pairwise MIS weights it by p̂_1 against p̂_0 and W stays near the current reservoir's.
TEST(Restir, PairwiseReuseBoundsANeighbourFromAFadedDomain) {
    const ReuseCandidate<int> inputs[2] = {{1, 1.0f, 4.0f, 1.0f}, {2, 1000.0f, 4.0f}};
    const auto target = [](int y, size_t i) { return i == 0 ? 1.0f : y == 2 ? 0.001f : 1.0f; };
    const std::span<const ReuseCandidate<int>> span(inputs, 2);
    const Reservoir<int> z = spatiotemporalReuse<int>(span, 100.0f, target, [](size_t) { return 0.5f; });
    const Reservoir<int> pairwise = pairwiseReuse<int>(span, 100.0f, target, [](size_t) { return 0.5f; });
    EXPECT_GT(z.W, 400.0f);
    // m_0(1) = a/(c_1·p̂_1(1) + a) = 4/8, m_1(2) = 4·0.001/(0.004 + 4): w_sum = 0.5 + 0.999 = 1.499.
    EXPECT_NEAR(pairwise.W, 0.5f + 4000.0f * 0.001f / 4.004f, 1e-4f);
}

TEST(Restir, EmptyStoreIsStreamingRISExactly) {
    TempDir dir;
    const auto s = differentiableScene(dir, occludedManyLights(), {});
    RenderOptions ris = restirOptions(4);
    ris.method = Method::RIS;
    const Image a = GradientRenderer(*s).render(ris).image;
    const ReservoirStore empty;
    const Image b = GradientRenderer(*s).render(restirOptions(4), {.previous = &empty}).image;
    const Image c = GradientRenderer(*s).render(restirOptions(4)).image;
    for (size_t i = 0; i < a.pixelCount(); ++i) {
        ASSERT_EQ(a[i], b[i]) << i;
        ASSERT_EQ(a[i], c[i]) << i;
    }
}

// A store is built (re-evaluated, k-d tree) only for a frame that another ReSTIR frame reuses:
// never for PT or RIS, nor after the last frame (on a 128², 512-spp RIS render it was 40 % of the
// time). The store timer is not started otherwise, so its total is exactly 0.
TEST(Restir, StoresOnlyWhatAFollowingFrameReuses) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {});
    SequenceOptions sequence;
    sequence.frames = 3;
    RenderOptions o = restirOptions();
    o.method = Method::RIS;
    EXPECT_EQ(renderSequence(*s, o, sequence).storeSeconds, 0.0);
    o.method = Method::ReSTIR;
    EXPECT_GT(renderSequence(*s, o, sequence).storeSeconds, 0.0);
    sequence.frames = 1;
    EXPECT_EQ(renderSequence(*s, o, sequence).storeSeconds, 0.0);
}

TEST(Restir, FramesAreUnbiasedUnderARectangularEmitter) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {});
    const std::vector<glm::dvec3> light = {{-0.4, -0.5, 1}, {0.6, -0.5, 1}, {0.6, 0.5, 1}, {-0.4, 0.5, 1}};
    SequenceOptions sequence;
    sequence.frames = 8;
    const auto stats = statisticsOverRuns(40, 100, [&](uint64_t seed) {
        RenderOptions o = restirOptions();
        o.seed = seed;
        return renderSequence(*s, o, sequence).mean;
    });
    ZTest z;
    const double albedo[3] = {0.5, 0.4, 0.3}, radiance[3] = {5, 4, 3};
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            for (int c = 0; c < 3; ++c) {
                const double ref = pixelAverage(s->scene().cameras[0], x, y, [&](glm::dvec3 p) {
                    return albedo[c] / M_PI * lambertIrradiance(p, light, radiance[c]);
                });
                z.add(stats[size_t(y * 8 + x)].mean[c], stats[size_t(y * 8 + x)].standardError[c], ref);
            }
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 1.6);
}

TEST(Restir, FramesAgreeWithPTOnAnOccludedManyLightScene) {
    TempDir dir;
    const auto s = differentiableScene(dir, occludedManyLights(), {});
    expectAgreesWithPT(*s, restirOptions(), 8, 200);
}

// Wide reuse across a sharp shadow boundary: neighbours on the shadowed side cannot produce the
// lit side's light samples, so the Z normalisation (line 9 of Algorithm 3, with visibility in p̂)
// is what keeps the lit side from darkening. Compared with PT as above.
TEST(Restir, WideReuseAcrossAShadowBoundaryStaysUnbiased) {
    TempDir dir;
    json scene = floorUnderLight();
    scene["shapes"][1]["transform"]["translate"] = {-0.6, 0.2, 1.0};
    scene["shapes"].push_back(
        {{"name", "wall"},
         {"type", "rectangle"},
         {"size", {0.6, 4}},
         {"material", "floor"},
         {"transform", {{"translate", {0.2, 0.0, 0.3}}, {"rotate", {{"axis", {0, 1, 0}}, {"angle_deg", 90}}}}}});
    const auto s = differentiableScene(dir, scene, {});
    RenderOptions wide = restirOptions();
    wide.restir.neighbours.count = 8;
    wide.restir.neighbours.radius = 0.2f;
    expectAgreesWithPT(*s, wide, 8, 500);
}

TEST(Restir, StoredReservoirsFollowMovingGeometry) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"floor.translate", "light.translate"});
    ReservoirStore store;
    GradientRenderer(*s).render(restirOptions(), {.next = &store});
    store.update(s->scene());
    ASSERT_GT(store.validCount(), 100u);
    std::vector<Vec3> before, lightsBefore;
    for (const StoredReservoir& r : store.reservoirs()) {
        before.push_back(r.position);
        lightsBefore.push_back(r.valid && r.W > 0.0f ? s->lights().resolve(r.y).position : Vec3(0.0f));
    }
    // Move the floor and the light by known translations.
    const Vec3 floorShift(0.25f, -0.1f, 0.05f), lightShift(-0.3f, 0.2f, 0.4f);
    std::vector<float> theta = s->parameterValues();
    for (int c = 0; c < 3; ++c) {
        theta[size_t(c)] += floorShift[c];
        theta[size_t(3 + c)] += lightShift[c];
    }
    s->setParameterValues(theta);
    store.update(s->scene());
    int checkedLights = 0;
    for (size_t i = 0; i < store.size(); ++i) {
        const StoredReservoir& r = store[i];
        if (!r.valid) continue;
        EXPECT_NEAR(glm::distance(r.position, before[i] + floorShift), 0.0f, 1e-5f) << i;
        if (r.W > 0.0f) {
            EXPECT_NEAR(glm::distance(s->lights().resolve(r.y).position, lightsBefore[i] + lightShift), 0.0f, 1e-5f)
                << i;
            ++checkedLights;
        }
    }
    EXPECT_GT(checkedLights, 100);
}

TEST(Restir, NeighboursAcrossACreaseAreRejectedByNormal) {
    TempDir dir;
    // Looking at a cube's edge: two faces with perpendicular normals meet at x = 0.5.
    const json scene = {
        {"camera",
         {{"eye", {2.0, 0.3, 2.0}}, {"target", {0.5, 0.0, 0.5}}, {"fov_y_deg", 30}, {"width", 16}, {"height", 16}}},
        {"materials", {{"white", {{"type", "diffuse"}, {"albedo", 0.5}}}}},
        {"shapes",
         {{{"name", "cube"}, {"type", "cube"}, {"size", 1.0}, {"material", "white"}},
          {{"name", "light"},
           {"type", "rectangle"},
           {"size", {1, 1}},
           {"emitter", {{"radiance", 5}}},
           {"transform", {{"translate", {1.5, 2.0, 1.5}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 135}}}}}}}}};
    const auto s = differentiableScene(dir, scene, {});
    ReservoirStore store;
    GradientRenderer(*s).render(restirOptions(4), {.next = &store});
    store.update(s->scene());
    NeighbourOptions wide;
    wide.count = 32;
    wide.radius = 10.0f;  // every reservoir is in range: only the normal test can reject
    const Vec3 onFrontFace(0.45f, 0.0f, 0.5f), frontNormal(0.0f, 0.0f, 1.0f);
    uint32_t slots[32];
    const int n = store.neighbours(onFrontFace, frontNormal, wide, s->scene().bounds().radius(), slots);
    ASSERT_GT(n, 0);
    for (int i = 0; i < n; ++i) EXPECT_GT(glm::dot(store[slots[i]].normal, frontNormal), 0.9f);
    // Without the normal test the same query returns reservoirs of the side face too.
    wide.normalThreshold = -1.0f;
    const int all = store.neighbours(onFrontFace, frontNormal, wide, s->scene().bounds().radius(), slots);
    int side = 0;
    for (int i = 0; i < all; ++i) side += glm::dot(store[slots[i]].normal, frontNormal) < 0.5f;
    EXPECT_GT(side, 0);
}

TEST(Restir, InteriorDerivativeWithReuseMatchesClosedForm) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {"light.translate"});
    const ad::ParamIndex k = s->parameters().scalarIndex("light.translate.z");
    SequenceOptions sequence;
    sequence.frames = 6;
    const auto stats = statisticsOverRuns(40, 400, [&](uint64_t seed) {
        RenderOptions o = restirOptions();
        o.seed = seed;
        return derivativeSequence(*s, k, GradientOptions(o), sequence).mean;
    });
    auto polygon = [](double z) {
        return std::vector<glm::dvec3>{{-0.4, -0.5, z}, {0.6, -0.5, z}, {0.6, 0.5, z}, {-0.4, 0.5, z}};
    };
    ZTest z;
    const double albedo[3] = {0.5, 0.4, 0.3}, radiance[3] = {5, 4, 3};
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            for (int c = 0; c < 3; ++c) {
                const double ref = pixelAverage(s->scene().cameras[0], x, y, [&](glm::dvec3 p) {
                    return albedo[c] / M_PI *
                           (lambertIrradiance(p, polygon(1.0001), radiance[c]) -
                            lambertIrradiance(p, polygon(0.9999), radiance[c])) /
                           2e-4;
                });
                z.add(stats[size_t(y * 8 + x)].mean[c], stats[size_t(y * 8 + x)].standardError[c], ref);
            }
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 1.6);
}

}  // namespace
}  // namespace psdr::test
