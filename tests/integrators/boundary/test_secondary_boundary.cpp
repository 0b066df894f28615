// Secondary boundary (paper §5.2, Eq. 21-26; docs/derivations.md §3.3) against exact references. A
// camera between an occluder and a floor looks down and sees only the floor and the occluder's
// shadow, so the whole derivative of the image with respect to the occluder's pose is the secondary
// boundary term. The floor's irradiance is exact: Lambert's formula for the emitter minus the part
// of it that the occluder hides from the floor point (the occluder projected from that point onto
// the emitter plane, clipped to the emitter: convex polygons in double). Pixel values are
// 16×16-point averages of it, and the reference dI/dθ is a central difference of those in double.
// Per-pixel z-tests over independent seeds: |z| < 5 on every pixel and channel, mean z² < 1.6 (1.6
// flags standard errors too small by 25%, or a bias of half a standard error everywhere). The
// per-sample estimates are heavy-tailed (J^B grows as the shadow plane grazes the receiver), so
// standard errors need many runs to be honest: with 32 runs a ReSTIR pixel reached |z| = 6.2, and
// the same pixel had |z| < 3.3 with 256 runs (a tail, not a bias); 64 PT runs and 128 RIS/ReSTIR
// runs of fewer samples each keep every setup below 3.5 here.
#include <gtest/gtest.h>

#include <psdr/integrators/pipeline/frame_sequence.h>
#include "tests/support/analytic.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

constexpr int kSize = 16;
constexpr double kAlbedo = 0.5;

// A square in a horizontal plane: centre, height, half size, rotation about z.
struct Square {
    double x = 0.0, y = 0.0, z = 0.0, half = 0.5, angleDegrees = 0.0;

    std::vector<glm::dvec3> corners() const {
        const double a = glm::radians(angleDegrees), c = std::cos(a), s = std::sin(a);
        std::vector<glm::dvec3> out;
        for (const glm::dvec2 corner : {glm::dvec2(-1, -1), glm::dvec2(1, -1), glm::dvec2(1, 1), glm::dvec2(-1, 1)}) {
            const glm::dvec2 l = corner * half;
            out.emplace_back(x + c * l.x - s * l.y, y + s * l.x + c * l.y, z);
        }
        return out;
    }
    json transform(bool facingDown) const {
        json t = {{"translate", {x, y, z}}, {"rotate", {{"axis", {0, 0, 1}}, {"angle_deg", angleDegrees}}}};
        if (facingDown) t["rotate"] = {{"axis", {1, 0, 0}}, {"angle_deg", 180}};  // emitters are not rotated about z
        return t;
    }
};

struct Emitter {
    Square square;
    double radiance;
};

// The floor under Lambertian emitters facing down, shadowed by the moving occluder and any fixed
// blockers; a camera below all of them looks down at the floor.
struct ShadowSetup {
    std::vector<Emitter> emitters = {{{0.0, 0.0, 1.5, 0.5}, 4.0}};
    Square occluder{0.05, -0.02, 0.6, 0.2, 20.0};
    std::vector<Square> blockers;

    json scene() const {
        json shapes = {{{"name", "floor"}, {"type", "rectangle"}, {"size", {6, 6}}, {"material", "floor"}},
                       {{"name", "occluder"},
                        {"type", "rectangle"},
                        {"size", {2 * occluder.half, 2 * occluder.half}},
                        {"material", "black"},
                        {"transform", occluder.transform(false)}}};
        for (size_t i = 0; i < blockers.size(); ++i)
            shapes.push_back({{"name", "blocker" + std::to_string(i)},
                              {"type", "rectangle"},
                              {"size", {2 * blockers[i].half, 2 * blockers[i].half}},
                              {"material", "black"},
                              {"transform", blockers[i].transform(false)}});
        for (size_t i = 0; i < emitters.size(); ++i) {
            const Emitter& e = emitters[i];
            shapes.push_back({{"name", "light" + std::to_string(i)},
                              {"type", "rectangle"},
                              {"size", {2 * e.square.half, 2 * e.square.half}},
                              {"emitter", {{"radiance", {e.radiance, e.radiance, e.radiance}}}},
                              {"transform", e.square.transform(true)}});
        }
        return {{"camera",
                 {{"eye", {0.0, 0.0, 0.45}},
                  {"target", {0.0, 0.0, 0.0}},
                  {"up", {0, 1, 0}},
                  {"fov_y_deg", 90},
                  {"width", kSize},
                  {"height", kSize}}},
                {"materials",
                 {{"floor", {{"type", "diffuse"}, {"albedo", kAlbedo}}},
                  {"black", {{"type", "diffuse"}, {"albedo", 0.0}}}}},
                {"shapes", shapes}};
    }
};

// The part of convex polygon `poly` inside convex polygon `clipper` (same plane z = const).
std::vector<glm::dvec3> clipConvex(std::vector<glm::dvec3> poly, const std::vector<glm::dvec3>& clipper) {
    double orientation = 0.0;
    for (size_t i = 0; i < clipper.size(); ++i) {
        const glm::dvec3 a = clipper[i], b = clipper[(i + 1) % clipper.size()];
        orientation += a.x * b.y - b.x * a.y;
    }
    for (size_t i = 0; i < clipper.size() && poly.size() >= 3; ++i) {
        const glm::dvec3 a = clipper[i], b = clipper[(i + 1) % clipper.size()];
        // Signed distance-like side of p: > 0 inside (left of a→b for a counter-clockwise clipper).
        auto side = [&](const glm::dvec3& p) {
            return ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) * orientation;
        };
        std::vector<glm::dvec3> out;
        for (size_t j = 0; j < poly.size(); ++j) {
            const glm::dvec3 p = poly[j], q = poly[(j + 1) % poly.size()];
            const double sp = side(p), sq = side(q);
            if (sp >= 0.0) out.push_back(p);
            if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
        }
        poly = out;
    }
    return poly;
}

// Lambert's formula, after dropping repeated vertices that clipping leaves (their edge has no
// plane and would make it NaN).
double irradiance(const glm::dvec3& p, const std::vector<glm::dvec3>& polygon) {
    std::vector<glm::dvec3> distinct;
    for (const glm::dvec3& v : polygon)
        if (distinct.empty() || glm::distance(v, distinct.back()) > 1e-12) distinct.push_back(v);
    while (distinct.size() > 1 && glm::distance(distinct.front(), distinct.back()) <= 1e-12) distinct.pop_back();
    return distinct.size() >= 3 ? lambertIrradiance(p, distinct, 1.0) : 0.0;
}

// Exact radiance of the floor point p: albedo/π · Σ_emitters L·(E(emitter) − E(hidden part)),
// the hidden part being the union of the occluders projected from p onto the emitter plane
// (inclusion–exclusion over pairs; the setups keep triple overlaps empty).
double floorRadiance(const glm::dvec3& p, const ShadowSetup& setup) {
    std::vector<Square> occluders = setup.blockers;
    occluders.push_back(setup.occluder);
    double radiance = 0.0;
    for (const Emitter& e : setup.emitters) {
        const std::vector<glm::dvec3> emitter = e.square.corners();
        std::vector<std::vector<glm::dvec3>> hidden;
        for (const Square& o : occluders) {
            std::vector<glm::dvec3> projected;
            for (const glm::dvec3& q : o.corners())
                projected.push_back(p + (q - p) * ((e.square.z - p.z) / (q.z - p.z)));
            hidden.push_back(clipConvex(projected, emitter));
        }
        double E = irradiance(p, emitter);
        for (size_t i = 0; i < hidden.size(); ++i) {
            E -= irradiance(p, hidden[i]);
            for (size_t j = i + 1; j < hidden.size(); ++j)
                if (hidden[i].size() >= 3 && hidden[j].size() >= 3)
                    E += irradiance(p, clipConvex(hidden[i], hidden[j]));
        }
        radiance += kAlbedo / M_PI * e.radiance * E;
    }
    return radiance;
}

double exactPixel(const Camera& camera, int x, int y, const ShadowSetup& setup) {
    constexpr int n = 16;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            sum += floorRadiance(floorPoint(camera, x + (i + 0.5f) / n, y + (j + 0.5f) / n), setup);
    return sum / (n * n);
}

// Runs `derivative(seed)` over seeds and z-tests every pixel against the exact reference for the
// parameter moved by `perturb(pose, h)`; returns Σ|reference| for a sanity bound.
template <class Perturb, class Derivative>
double expectMatchesExactDerivative(const Camera& camera, const ShadowSetup& setup, Perturb perturb, double h, int runs,
                                    Derivative derivative, const char* label) {
    const auto stats = statisticsOverRuns(runs, 100, derivative);
    ZTest z;
    double referenceSum = 0.0, absoluteSum = 0.0, estimateSum = 0.0, estimateSumVariance = 0.0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            ShadowSetup plus = setup, minus = setup;
            perturb(plus.occluder, h);
            perturb(minus.occluder, -h);
            const double reference = (exactPixel(camera, x, y, plus) - exactPixel(camera, x, y, minus)) / (2.0 * h);
            const PixelStatistics& p = stats[size_t(y * kSize + x)];
            for (int c = 0; c < 3; ++c) {
                const double zc = (p.mean[c] - reference) / std::max(p.standardError[c], 1e-12);
                if (std::abs(zc) > 4.0)
                    std::printf("  pixel %d,%d: %.5f ± %.5f, exact %.5f\n", x, y, p.mean[c], p.standardError[c],
                                reference);
                if (p.standardError[c] == 0.0)
                    EXPECT_NEAR(p.mean[c], reference, 1e-3) << label << " pixel " << x << "," << y;
                else
                    z.add(p.mean[c], p.standardError[c], reference);
            }
            referenceSum += reference;
            absoluteSum += std::abs(reference);
            estimateSum += p.mean[0];
            estimateSumVariance += p.standardError[0] * p.standardError[0];
        }
    std::printf("%s: image sum of dI/dθ %.5f ± %.5f (exact %.5f), max |z| %.2f, mean z² %.2f over %d values\n", label,
                estimateSum, std::sqrt(estimateSumVariance), referenceSum, z.maxAbsZ, z.meanZ2(), z.count);
    EXPECT_LT(z.maxAbsZ, 5.0) << label;
    EXPECT_LT(z.meanZ2(), 1.6) << label;
    return absoluteSum;
}

// PT draws many cheap samples; RIS and ReSTIR spend 3 rays per candidate (and per reused
// neighbour), so they get fewer samples per run and more runs (see the top of the file).
GradientOptions secondaryOptions(Method method, uint64_t seed) {
    GradientOptions o;
    o.method = method;
    o.spp = 4;
    o.seed = seed;
    o.showProgress = false;
    o.terms = GradientTerms::all();
    o.ris.candidates = 4;
    o.secondarySamples = (method == Method::PT ? 128 : 8) * kSize * kSize;
    return o;
}

int runsFor(Method method) { return method == Method::PT ? 64 : 128; }

// The derivative images of `method` (ReSTIR: the mean of 4 frames, each reusing the previous
// frame's reservoirs, after 2 burn-in frames) against the exact reference.
void expectShadowDerivative(const ShadowSetup& setup, const std::string& block, const std::string& selector,
                            const std::function<void(Square&, double)>& perturb, double h, Method method,
                            double minimumDerivative) {
    TempDir dir;
    const auto s = differentiableScene(dir, setup.scene(), {block});
    const ad::ParamIndex k = s->parameters().scalarIndex(selector);
    const std::string label = selector + " (" + methodName(method) + ")";
    const double sum = expectMatchesExactDerivative(
        s->scene().cameras[0], setup, perturb, h, runsFor(method),
        [&](uint64_t seed) {
            if (method != Method::ReSTIR)
                return GradientRenderer(*s).derivativeImage(k, secondaryOptions(method, seed)).image;
            return derivativeSequence(*s, k, secondaryOptions(method, seed), SequenceOptions{4, 2, std::nullopt}).mean;
        },
        label.c_str());
    EXPECT_GT(sum, minimumDerivative) << "the test scene must have a sizeable derivative";
}

void translateX(Square& s, double h) { s.x += h; }
void rotate(Square& s, double h) { s.angleDegrees += h; }

TEST(SecondaryBoundary, TranslatingOccluderSeenOnlyThroughItsShadow) {
    expectShadowDerivative(ShadowSetup{}, "occluder.translate", "occluder.translate.x", translateX, 1e-3, Method::PT,
                           10.0);
}

TEST(SecondaryBoundary, RotatingOccluderSeenOnlyThroughItsShadow) {
    expectShadowDerivative(ShadowSetup{}, "occluder.rotate", "occluder.rotate", rotate, 1e-2, Method::PT, 0.02);
}

TEST(SecondaryBoundary, RisAndRestirStayUnbiased) {
    expectShadowDerivative(ShadowSetup{}, "occluder.translate", "occluder.translate.x", translateX, 1e-3, Method::RIS,
                           10.0);
    expectShadowDerivative(ShadowSetup{}, "occluder.translate", "occluder.translate.x", translateX, 1e-3,
                           Method::ReSTIR, 10.0);
}

// Paper Fig. 9/14 situations: the occluder between a small bright emitter and a large dim one
// that a fixed blocker partly hides (the blocker's shadow overlaps the occluder's).
TEST(SecondaryBoundary, OccluderBetweenTwoEmittersOneOfThemPartlyBlocked) {
    ShadowSetup setup;
    setup.emitters = {{{-0.35, 0.1, 1.2, 0.08}, 60.0}, {{0.4, 0.0, 1.6, 0.6}, 2.0}};
    setup.blockers = {{0.45, 0.35, 1.1, 0.25, 10.0}};
    for (const Method method : {Method::PT, Method::ReSTIR})
        expectShadowDerivative(setup, "occluder.translate", "occluder.translate.x", translateX, 1e-3, method, 5.0);
}

// Eq. 27: a finely tessellated sphere under the floor has thousands of edges that can be
// silhouettes of the emitter but that the floor hides from it; by length alone almost every edge
// sample lands there and is wasted. With the previous frames' edge reservoirs as a guide the
// sampler learns that only the occluder's edges carry weight. Same ReSTIR sequence and sample
// counts with the guide on and off; the variance across runs of the derivative image is compared.
TEST(SecondaryBoundary, EdgeImportanceSamplingLowersVarianceWhenMostEdgesAreHidden) {
    TempDir dir;
    json scene = ShadowSetup{}.scene();
    scene["shapes"].push_back({{"name", "clutter"},
                               {"type", "sphere"},
                               {"radius", 0.8},
                               {"subdivisions", 4},
                               {"material", "black"},
                               {"transform", {{"translate", {0, 0, -1}}}}});
    const auto s = differentiableScene(dir, scene, {"occluder.translate"});
    const ad::ParamIndex k = s->parameters().scalarIndex("occluder.translate.x");
    auto meanVariance = [&](bool guided) {
        const int runs = 16;
        const auto stats = statisticsOverRuns(runs, 300, [&](uint64_t seed) {
            GradientOptions o = secondaryOptions(Method::ReSTIR, seed);
            o.terms = GradientTerms{.secondary = true};
            o.edgeGuide.enabled = guided;
            return derivativeSequence(*s, k, o, SequenceOptions{3, 2, std::nullopt}).last;
        });
        double sum = 0.0;
        for (const PixelStatistics& p : stats) sum += p.standardError[0] * p.standardError[0] * runs;
        return sum / double(stats.size());
    };
    const double byLength = meanVariance(false), guided = meanVariance(true);
    std::printf(
        "secondary derivative, mean per-pixel variance over runs: by length %.4g, Eq. 27 guide %.4g (%.1fx lower)\n",
        byLength, guided, byLength / guided);
    EXPECT_LT(guided * 3.0, byLength);
}

// Forward ReSTIR frames while the occluder moves (an animated shadow, as in an optimisation of its
// pose): each frame reuses reservoirs made on the previous frame's geometry, whose targets in the
// Z test must be evaluated on that geometry (§3.2). Per-pixel z-tests of the last of 10 frames
// over 48 runs against the exact image at the final pose.
ZTest movingShadowStatistics(float confidenceCap, ReuseWeights weights = ReuseWeights::Algorithm3) {
    const ShadowSetup start;
    ShadowSetup end = start;
    constexpr int kFrames = 10;
    constexpr double kStep = 0.006;
    end.occluder.x += kStep * (kFrames - 1);
    TempDir dir;
    const auto s = differentiableScene(dir, start.scene(), {"occluder.translate"});
    const auto stats = statisticsOverRuns(48, 500, [&](uint64_t seed) {
        s->setParameterValues(
            std::vector<float>{float(start.occluder.x), float(start.occluder.y), float(start.occluder.z)});
        RenderOptions o = secondaryOptions(Method::ReSTIR, seed);
        o.restir.confidenceCap = confidenceCap;
        o.restir.weights = weights;
        return renderSequence(*s, o, SequenceOptions{kFrames, 0, Animation{"occluder.translate.x", float(kStep)}}).last;
    });
    ZTest z;
    const Camera& camera = s->scene().cameras[0];
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const double reference = exactPixel(camera, x, y, end);
            const PixelStatistics& p = stats[size_t(y * kSize + x)];
            for (int c = 0; c < 3; ++c) {
                // In the umbra every run gives exactly 0.
                if (p.standardError[c] == 0.0) EXPECT_NEAR(p.mean[c], reference, 1e-6);
                else
                    z.add(p.mean[c], p.standardError[c], reference);
            }
        }
    std::printf(
        "ReSTIR frames under a moving shadow, %s weights, confidence cap %g: max |z| %.2f, mean z² %.2f over %d "
        "values\n",
        weights == ReuseWeights::Pairwise ? "pairwise" : "Algorithm 3", double(confidenceCap), z.maxAbsZ, z.meanZ2(),
        z.count);
    return z;
}

// With a confidence cap of 1 (a one-frame history) the frames are unbiased: max |z| 3.1, mean z²
// 1.13. Evaluating the neighbours' targets on the current geometry instead gave mean z² 9.6 here
// (the image darkens where the shadow moves), and 44 with a cap of 20.
TEST(SecondaryBoundary, RestirFramesUnderAMovingShadowAreUnbiased) {
    const ZTest z = movingShadowStatistics(1.0f);
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 1.6);
}

// A long history: a cap of 20 candidate counts (the default before docs/restir.md's reuse study).
constexpr float kLongHistory = 20.0f;

// With Algorithm 3 and a long history a residual bias remains, growing with the motion per frame
// and the history length: 3-5% darker where the shadow uncovers the floor (mean z² 2.8; 1.3
// without motion). Open in issue 8; this guards against the 44 of the old reuse.
TEST(SecondaryBoundary, RestirResidualBiasUnderAMovingShadowWithLongHistories) {
    const ZTest z = movingShadowStatistics(kLongHistory);
    EXPECT_LT(z.meanZ2(), 4.0);
}

// Pairwise MIS weights (ReuseWeights::Pairwise) with a long history: no residual bias.
TEST(SecondaryBoundary, PairwiseReuseUnderAMovingShadowWithLongHistoriesIsUnbiased) {
    const ZTest z = movingShadowStatistics(kLongHistory, ReuseWeights::Pairwise);
    EXPECT_LT(z.maxAbsZ, 5.0);
    EXPECT_LT(z.meanZ2(), 1.6);
}

}  // namespace
}  // namespace psdr::test
