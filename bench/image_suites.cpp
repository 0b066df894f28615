#include "bench/image_suites.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <psdr/core/atomic_file.h>
#include <psdr/core/resources.h>
#include <psdr/core/svg_plot.h>
#include <psdr/integrators/pipeline/frame_sequence.h>
#include "bench/equal_time.h"

namespace psdr::bench {
namespace {

constexpr GradientTerms kInterior{.interior = true};
constexpr GradientTerms kAllTerms = GradientTerms::all();
constexpr int kCandidates = 4;
// Series colours of the error-against-time plots (the anchor is drawn solid, the others dashed).
const char* const kPlotColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

// A derivative-image estimator: the sum of one or more timed parts. Fig. 7's "ReSTIR on some terms"
// is such a sum (a RIS part for some terms, a ReSTIR part for the others), because GradientOptions
// has one light strategy for all terms.
struct Variant {
    std::string name;
    std::vector<GradientOptions> parts;
};

// What a suite's variants estimate: the rendered image I, or the derivative image dI/dθ.
enum class Quantity { Forward, Derivative };

struct Suite {
    std::string name, figure, sceneDir;  // sceneDir under data/scenes/paper
    GradientTerms terms;                 // of the reference
    int referenceSpp;                    // quick mode; times SuiteSettings::referenceScale
    std::vector<Variant> variants;
    std::string anchor;  // the variant the others are compared with
    Quantity quantity = Quantity::Derivative;
    Lighting lighting = Lighting::Easy;  // which of the scene's files bench.json names
};

// A scene's name in suite names and titles: "knot", or "knot_paper" / "knot (paper lighting)".
std::string sceneLabel(const std::string& scene, Lighting lighting) {
    return lighting == Lighting::Paper ? scene + "_paper" : scene;
}
std::string sceneTitle(const std::string& scene, Lighting lighting) {
    return lighting == Lighting::Paper ? scene + " (paper lighting)" : scene;
}

GradientOptions options(Method method, int spp, GradientTerms terms) {
    RenderOptions o;
    o.method = method;
    o.spp = spp;
    o.ris.candidates = kCandidates;
    o.showProgress = false;
    return GradientOptions(o, terms);
}

// Eq. 27 on or off; `lengthFraction` is its ε, the fraction of edge samples drawn by length alone.
GradientOptions withEdgeGuide(GradientOptions o, bool enabled, float lengthFraction = EdgeGuideOptions{}.epsilon) {
    o.edgeGuide = {enabled, lengthFraction};
    return o;
}

GradientOptions antithetic(GradientOptions o, int group, bool sharedNeighbours) {
    o.antithetic = group;
    o.restir.shareAntitheticNeighbours = sharedNeighbours;
    return o;
}

std::vector<Suite> suites() {
    const GradientTerms interiorPrimaryPixel{.interior = true, .primary = true, .pixel = true};
    const GradientTerms boundaries{.primary = true, .pixel = true, .secondary = true};
    const GradientTerms secondary{.secondary = true};
    return {
        {"fig9_tree",
         "Fig. 9: full derivative (all terms) of a tree's shadow",
         "tree",
         kAllTerms,
         4096,
         {{"pt", {options(Method::PT, 1, kAllTerms)}},
          {"ris", {options(Method::RIS, 1, kAllTerms)}},
          {"restir", {options(Method::ReSTIR, 1, kAllTerms)}},
          {"restir_no_edge_guide", {withEdgeGuide(options(Method::ReSTIR, 1, kAllTerms), false)}},
          {"restir_edge_guide_eps0.5", {withEdgeGuide(options(Method::ReSTIR, 1, kAllTerms), true, 0.5f)}}},
         "restir"},
        {"fig7_knot",
         "Fig. 7: ReSTIR applied to some terms (all terms estimated)",
         "knot",
         kAllTerms,
         4096,
         {{"ris", {options(Method::RIS, 1, kAllTerms)}},
          {"b1_restir_interior", {options(Method::ReSTIR, 1, kInterior), options(Method::RIS, 1, boundaries)}},
          {"b2_restir_interior_primary_pixel",
           {options(Method::ReSTIR, 1, interiorPrimaryPixel), options(Method::RIS, 1, secondary)}},
          {"b3_restir_all", {withEdgeGuide(options(Method::ReSTIR, 1, kAllTerms), false)}},
          {"b4_restir_all_edge_guide", {withEdgeGuide(options(Method::ReSTIR, 1, kAllTerms), true)}}},
         "b4_restir_all_edge_guide"},
        {"fig8_pig",
         "Fig. 8: interior derivative, antithetic sampling",
         "pig",
         kInterior,
         1024,
         {{"ris_anti0", {options(Method::RIS, 4, kInterior)}},
          {"ris_anti2", {antithetic(options(Method::RIS, 4, kInterior), 2, true)}},
          {"ris_anti4", {antithetic(options(Method::RIS, 4, kInterior), 4, true)}},
          {"restir_anti0", {options(Method::ReSTIR, 4, kInterior)}},
          {"restir_anti2_independent", {antithetic(options(Method::ReSTIR, 4, kInterior), 2, false)}},
          {"restir_anti2_shared", {antithetic(options(Method::ReSTIR, 4, kInterior), 2, true)}},
          {"restir_anti4_independent", {antithetic(options(Method::ReSTIR, 4, kInterior), 4, false)}},
          {"restir_anti4_shared", {antithetic(options(Method::ReSTIR, 4, kInterior), 4, true)}}},
         "restir_anti0"},
    };
}

// Issue 9's table: each derivative component alone, PT vs RIS vs ReSTIR at equal time, on the
// Knot, Key and Tree (every term) and on Oxalis (the interior term of a texel), in both lighting
// regimes.
std::vector<Suite> componentSuites() {
    const std::pair<const char*, GradientTerms> terms[] = {{"interior", kInterior},
                                                           {"primary", GradientTerms{.primary = true}},
                                                           {"pixel", GradientTerms{.pixel = true}},
                                                           {"secondary", GradientTerms{.secondary = true}}};
    auto suite = [](const std::string& scene, Lighting lighting, const std::string& term, GradientTerms t) {
        return Suite{"components_" + sceneLabel(scene, lighting) + "_" + term,
                     "Component " + term + " of the " + sceneTitle(scene, lighting) + " derivative",
                     scene,
                     t,
                     1024,
                     {{"pt", {options(Method::PT, 1, t)}},
                      {"ris", {options(Method::RIS, 1, t)}},
                      {"restir", {options(Method::ReSTIR, 1, t)}}},
                     "restir",
                     Quantity::Derivative,
                     lighting};
    };
    std::vector<Suite> all;
    for (Lighting lighting : kLightings) {
        for (const char* scene : {"knot", "key", "tree"})
            for (const auto& [name, t] : terms) all.push_back(suite(scene, lighting, name, t));
        all.push_back(suite("oxalis", lighting, "interior", kInterior));
    }
    return all;
}

GradientOptions withReuseWeights(GradientOptions o, ReuseWeights weights) {
    o.restir.weights = weights;
    return o;
}

// Issue 9's forward row: the rendered image of the Knot, Key, Tree, Oxalis and Painting, PT vs RIS
// vs ReSTIR (the light-selection noise that ReSTIR's reuse targets, with no derivative on top), and
// ReSTIR with pairwise MIS reuse weights instead of Algorithm 3's (docs/restir.md), in both
// lighting regimes.
std::vector<Suite> forwardSuites() {
    const GradientOptions restir = options(Method::ReSTIR, 1, kInterior);
    std::vector<Suite> all;
    for (const char* scene : {"knot", "key", "tree", "oxalis", "painting"})
        for (Lighting lighting : kLightings)
            all.push_back({"forward_" + sceneLabel(scene, lighting),
                           "Forward image of the " + sceneTitle(scene, lighting),
                           scene,
                           kInterior,
                           4096,
                           {{"pt", {options(Method::PT, 1, kInterior)}},
                            {"ris", {options(Method::RIS, 1, kInterior)}},
                            {"restir", {restir}},
                            {"restir_pairwise", {withReuseWeights(restir, ReuseWeights::Pairwise)}}},
                           "restir",
                           Quantity::Forward,
                           lighting});
    return all;
}

struct Run {
    Image last, mean;            // the last frame and the mean of the frames after burn-in
    double seconds;              // wall time per frame, burn-in included
    double warmupSeconds = 0.0;  // of which, over the whole sequence: the burn-in frames
    double storeSeconds = 0.0;   // per frame: reservoir store updates and k-d tree builds
    double reuseSeconds = 0.0;   // thread time in neighbour search and merging, per frame
};

// Frames after burn-in, and the burn-in that only ReSTIR parts get (PT and RIS keep no history).
struct Sequence {
    int frames, burnIn;
};

// Every part runs as a frame sequence (for ReSTIR, burn-in frames fill the interior and edge
// reservoirs, then every frame reuses the previous one's) and is charged the whole sequence's
// time, burn-in included, per frame after burn-in.
Run runPart(DifferentiableScene& scene, ad::ParamIndex k, const GradientOptions& o, Quantity quantity, Sequence shape) {
    SequenceOptions sequence;
    sequence.frames = shape.frames;
    sequence.burnIn = o.method == Method::ReSTIR ? shape.burnIn : 0;
    Timer timer;
    double warmup = 0.0;
    int done = 0;
    sequence.onFrame = [&] {
        if (++done == sequence.burnIn) warmup = timer.seconds();
    };
    const SequenceResult r =
        quantity == Quantity::Forward ? renderSequence(scene, o, sequence) : derivativeSequence(scene, k, o, sequence);
    return {r.last,
            r.mean,
            timer.seconds() / shape.frames,
            warmup,
            r.storeSeconds / shape.frames,
            r.reuseSeconds / shape.frames};
}

void addImage(Image& sum, const Image& part) {
    for (size_t i = 0; i < part.pixelCount(); ++i) sum[i] += part[i];
}

Run runVariant(DifferentiableScene& scene, ad::ParamIndex k, const Variant& v, Quantity quantity, int sppScale,
               uint64_t seed, Sequence shape, int resolution) {
    Run total{Image(resolution, resolution), Image(resolution, resolution), 0.0};
    for (GradientOptions o : v.parts) {
        o.spp *= sppScale;
        o.seed = seed;
        const Run part = runPart(scene, k, o, quantity, shape);
        addImage(total.last, part.last);
        addImage(total.mean, part.mean);
        total.seconds += part.seconds;
        total.warmupSeconds += part.warmupSeconds;
        total.storeSeconds += part.storeSeconds;
        total.reuseSeconds += part.reuseSeconds;
    }
    return total;
}

// PT with many samples (all of the suite's terms), in two independent halves.
Reference suiteReference(DifferentiableScene& scene, ad::ParamIndex k, const Suite& suite, const SuiteSettings& s,
                         const std::filesystem::path& dir) {
    const int spp = suite.referenceSpp * s.referenceScale;
    const std::filesystem::path file =
        dir / ("reference_" + suite.name + "_" + std::to_string(s.resolution) + "_" + std::to_string(spp) + ".exr");
    return cachedReference(file, [&](uint64_t seed) {
        GradientOptions o = options(Method::PT, spp / 2, suite.terms);
        o.seed = seed;
        return runPart(scene, k, o, suite.quantity, {1, 0}).last;
    });
}

// Whether a variant has a ReSTIR part, the only kind that runs burn-in frames.
bool keepsHistory(const Variant& v) {
    return std::any_of(v.parts.begin(), v.parts.end(),
                       [](const GradientOptions& o) { return o.method == Method::ReSTIR; });
}

// One rung of a ladder: means over the seeds.
struct Rung {
    double seconds = 0.0;        // charged per frame
    double warmupSeconds = 0.0;  // the burn-in frames of one sequence
    ImageErrors last, mean;      // of the last frame and of the mean over the frames
};

// The equal-time measures, each an error that falls as t^(−1/2) (the relative MSEs by their roots).
struct Measure {
    const char* name;
    double (*of)(const Rung&);
    bool root;  // of() is the root of the measure
    double value(double error) const { return root ? error * error : error; }
};
const Measure kMeasures[] = {{"relL2", [](const Rung& r) { return r.last.relL2; }, false},
                             {"relMSE", [](const Rung& r) { return std::sqrt(r.last.relMse); }, true},
                             {"relL2 of the mean", [](const Rung& r) { return r.mean.relL2; }, false},
                             {"relMSE of the mean", [](const Rung& r) { return std::sqrt(r.mean.relMse); }, true}};

struct VariantResult {
    std::vector<int> spp;
    std::vector<Rung> rungs;
    std::vector<LadderPoint> ladder(const Measure& m) const {
        std::vector<LadderPoint> points;
        for (const Rung& r : rungs) points.push_back({r.seconds, m.of(r)});
        return points;
    }
};

// What every measurement of one suite shares.
struct SuiteRun {
    DifferentiableScene& scene;
    ad::ParamIndex k;
    const Suite& suite;
    const std::string& parameter;
    const Reference& reference;
    const SuiteSettings& settings;
    Report& report;
};

// The variant at one spp multiplier of its base, over the seeds (one JSON record per run).
Rung measureRung(const SuiteRun& run, const Variant& v, int scale, Sequence shape, const char* kind) {
    const SuiteSettings& s = run.settings;
    Rung rung;
    for (int seed = 1; seed <= s.seeds; ++seed) {
        const Run r = runVariant(run.scene, run.k, v, run.suite.quantity, scale, uint64_t(seed), shape, s.resolution);
        const ImageErrors last = imageErrors(r.last, run.reference), frameMean = imageErrors(r.mean, run.reference);
        rung.seconds += r.seconds / s.seeds;
        rung.warmupSeconds += r.warmupSeconds / s.seeds;
        rung.last.relL2 += last.relL2 / s.seeds;
        rung.last.relMse += last.relMse / s.seeds;
        rung.mean.relL2 += frameMean.relL2 / s.seeds;
        rung.mean.relMse += frameMean.relMse / s.seeds;
        run.report.record({{"suite", run.suite.name},
                           {"kind", kind},
                           {"scene", run.suite.sceneDir},
                           {"lighting", lightingName(run.suite.lighting)},
                           {"parameter", run.parameter},
                           {"variant", v.name},
                           {"spp", v.parts.front().spp * scale},
                           {"seed", seed},
                           {"time_s", r.seconds},
                           {"warmup_s", r.warmupSeconds},
                           {"store_s", r.storeSeconds},
                           {"reuse_thread_s", r.reuseSeconds},
                           {"rel_error", last.relL2},
                           {"rel_mse", last.relMse},
                           {"mean_rel_error", frameMean.relL2},
                           {"mean_rel_mse", frameMean.relMse},
                           {"mse_epsilon", run.reference.mseEpsilon()},
                           {"frames", shape.frames},
                           {"burn_in", keepsHistory(v) ? shape.burnIn : 0},
                           {"resolution", s.resolution},
                           {"reference_rel_error", run.reference.relativeError},
                           {"reference_rel_mse", run.reference.relativeMse}});
    }
    return rung;
}

VariantResult measureVariant(const SuiteRun& run, const Variant& v, const std::vector<int>& scales) {
    VariantResult result;
    for (int scale : scales) {
        result.spp.push_back(v.parts.front().spp * scale);
        result.rungs.push_back(measureRung(run, v, scale, {run.settings.frames, run.settings.burnIn}, "run"));
    }
    return result;
}

// ReSTIR at steady state: a burn-in of 40 frames, and at least twice the confidence cap in frames
// (the reservoirs' M, which temporal reuse alone raises by the candidate count a frame, is capped
// long before), charged per frame after the burn-in, whose time is reported apart. It runs at the
// anchor ladder's middle spp multiplier, so that its time per frame falls inside the other
// variants' ladders.
constexpr int kSteadyBurnIn = std::max(40, int(2.0f * RestirOptions{}.confidenceCap));

int steadyScale(const SuiteSettings& s) { return s.anchorLadder[s.anchorLadder.size() / 2]; }

Rung measureSteadyState(const SuiteRun& run, const Variant& anchor) {
    Rung steady =
        measureRung(run, anchor, steadyScale(run.settings), {run.settings.frames, kSteadyBurnIn}, "steady_state");
    steady.seconds -= steady.warmupSeconds / run.settings.frames;
    return steady;
}

// Spp multipliers whose predicted times (linear in spp from one pilot run at the base spp) are
// the settings' fractions of `time`, so that the ladder brackets the common time; at least two.
std::vector<int> matchedScales(const SuiteRun& run, const Variant& v, double time) {
    const SuiteSettings& s = run.settings;
    const double pilot =
        runVariant(run.scene, run.k, v, run.suite.quantity, 1, 99, {s.frames, s.burnIn}, s.resolution).seconds;
    std::vector<int> scales;
    for (double fraction : s.matchedFractions) {
        const int scale = unitsFitting(fraction * time, pilot);
        if (scales.empty() || scale > scales.back()) scales.push_back(scale);
    }
    if (scales.size() == 1) scales.push_back(2 * scales.back());
    return scales;
}

template <class T, class Format>
std::string joined(const std::vector<T>& values, const Format& format) {
    std::string text;
    for (const T& v : values) text += (text.empty() ? "" : ", ") + format(v);
    return text;
}

std::string number(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

constexpr size_t kMeasureCount = std::size(kMeasures);
using Costs = std::array<Interpolated, kMeasureCount>;  // error² × time, one a measure

Costs costsAtTime(const VariantResult& r, double seconds) {
    Costs costs;
    for (size_t m = 0; m < kMeasureCount; ++m) costs[m] = costAtTime(r.ladder(kMeasures[m]), seconds);
    return costs;
}

Costs costsOf(const Rung& rung) {
    Costs costs;
    for (size_t m = 0; m < kMeasureCount; ++m)
        costs[m] = {kMeasures[m].of(rung) * kMeasures[m].of(rung) * rung.seconds, false};
    return costs;
}

// The measures' own values (relL2 as it is, the relative MSEs squared back) from their costs.
std::string measureValues(const Costs& costs, double seconds) {
    std::string cell;
    for (size_t m = 0; m < kMeasureCount; ++m) {
        const double e = std::sqrt(costs[m].value / seconds);
        cell += (m ? " · " : "") + number("%.4g", kMeasures[m].value(e)) + (costs[m].extrapolated ? "†" : "");
    }
    return cell;
}

std::string costRatios(const Costs& costs, const Costs& over) {
    std::string cell;
    for (size_t m = 0; m < kMeasureCount; ++m)
        cell += (m ? " · " : "") + number("%.2f", costs[m].value / over[m].value) + (costs[m].extrapolated ? "†" : "");
    return cell;
}

nlohmann::json costRatioRecord(const Costs& costs, const Costs& over) {
    nlohmann::json record;
    for (size_t m = 0; m < kMeasureCount; ++m) record[kMeasures[m].name] = costs[m].value / over[m].value;
    return record;
}

nlohmann::json valueRecord(const Costs& costs, double seconds) {
    nlohmann::json record;
    for (size_t m = 0; m < kMeasureCount; ++m)
        record[kMeasures[m].name] = kMeasures[m].value(std::sqrt(costs[m].value / seconds));
    return record;
}

// The measures' names in the order of the cells.
std::string measureOrder() {
    std::string names;
    for (const Measure& m : kMeasures) names += (names.empty() ? "" : " · ") + std::string(m.name);
    return names;
}

// The equal-time table of one suite: every variant's ladder, its errors at the common time, their
// costs (error² × time) over the anchor's, and how long it needs to reach the anchor's relL2.
std::string equalTimeTable(const Suite& suite, const std::vector<VariantResult>& results, size_t anchor, double time,
                           Report& report, std::string& summaryRatios) {
    const std::vector<LadderPoint> anchorLadder = results[anchor].ladder(kMeasures[0]);
    const Interpolated anchorError = errorAtTime(anchorLadder, time);
    const Costs anchorCosts = costsAtTime(results[anchor], time);
    std::string table =
        "Common time " + number("%.4f", time) + " s per frame. Errors at the common time and their " +
        "error² × time over " + suite.anchor + "'s, each as " + measureOrder() +
        " († extrapolated).\n\n| variant | spp ladder | s/frame | warm-up s | relL2 | errors at common time | "
        "error² × time / " +
        suite.anchor + " | time to " + suite.anchor + "'s relL2 / common time |\n|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < results.size(); ++i) {
        const std::vector<LadderPoint> ladder = results[i].ladder(kMeasures[0]);
        const Interpolated e = errorAtTime(ladder, time);
        const Costs costs = costsAtTime(results[i], time);
        if (i != anchor)
            summaryRatios +=
                (summaryRatios.empty() ? "" : "; ") + suite.variants[i].name + " " + costRatios(costs, anchorCosts);
        const Interpolated t = timeForError(ladder, anchorError.value);
        table += "| " + suite.variants[i].name + " | " +
                 joined(results[i].spp, [](int n) { return std::to_string(n); }) + " | " +
                 joined(results[i].rungs, [](const Rung& r) { return number("%.3f", r.seconds); }) + " | " +
                 joined(results[i].rungs, [](const Rung& r) { return number("%.3f", r.warmupSeconds); }) + " | " +
                 joined(ladder, [](const LadderPoint& p) { return number("%.4f", p.error); }) + " | " +
                 measureValues(costs, time) + " | " + costRatios(costs, anchorCosts) + " | " +
                 number("%.2f", t.value / time) + (t.extrapolated ? "†" : "") + " |\n";
        report.record({{"suite", suite.name},
                       {"variant", suite.variants[i].name},
                       {"kind", "equal_time"},
                       {"common_time_s", time},
                       {"error_at_common_time", e.value},
                       {"extrapolated", e.extrapolated},
                       {"errors_at_common_time", valueRecord(costs, time)},
                       {"error_ratio_to_anchor", e.value / anchorError.value},
                       {"anchor", suite.anchor},
                       {"cost_ratio_to_anchor", costRatioRecord(costs, anchorCosts)},
                       {"time_to_anchor_error_s", t.value}});
    }
    return table;
}

// The anchor at steady state against every variant's ladder at its time per frame.
std::string steadyStateTable(const Suite& suite, const std::vector<VariantResult>& results, const Rung& steady,
                             int steadySpp, Report& report, std::string& summaryRatios) {
    const Costs steadyCosts = costsOf(steady);
    std::string table =
        "**Steady state**: " + suite.anchor + " at " + std::to_string(steadySpp) + " spp after " +
        std::to_string(kSteadyBurnIn) + " burn-in frames (warm-up " + number("%.3f", steady.warmupSeconds) + " s), " +
        number("%.4f", steady.seconds) + " s per frame after it; errors " + measureValues(steadyCosts, steady.seconds) +
        ". Each variant's error² × time at that time over the steady anchor's:\n\n| variant | error² × time / steady " +
        suite.anchor + " |\n|---|---|\n";
    nlohmann::json ratios;
    for (size_t i = 0; i < results.size(); ++i) {
        const Costs costs = costsAtTime(results[i], steady.seconds);
        const std::string cell = costRatios(costs, steadyCosts);
        table += "| " + suite.variants[i].name + " | " + cell + " |\n";
        if (suite.variants[i].name != suite.anchor)
            summaryRatios += (summaryRatios.empty() ? "" : "; ") + suite.variants[i].name + " " + cell;
        ratios[suite.variants[i].name] = costRatioRecord(costs, steadyCosts);
    }
    report.record({{"suite", suite.name},
                   {"variant", suite.anchor},
                   {"kind", "steady_state_summary"},
                   {"spp", steadySpp},
                   {"burn_in", kSteadyBurnIn},
                   {"time_s", steady.seconds},
                   {"warmup_s", steady.warmupSeconds},
                   {"rel_error", steady.last.relL2},
                   {"rel_mse", steady.last.relMse},
                   {"mean_rel_error", steady.mean.relL2},
                   {"mean_rel_mse", steady.mean.relMse},
                   {"cost_ratio_to_steady", ratios}});
    return table;
}

void runSuite(const Suite& suite, const SuiteSettings& s, const std::filesystem::path& dir, Report& report) {
    const std::filesystem::path sceneDir =
        std::filesystem::path(PSDR_SOURCE_DIR) / "data/scenes/paper" / suite.sceneDir;
    if (!std::filesystem::exists(sceneDir / "bench.json")) {
        std::fprintf(stderr, "psdr-bench: %s skipped: %s missing\n", suite.name.c_str(), sceneDir.c_str());
        report.markdown += "## " + suite.figure + "\n\nSkipped: " + sceneDir.string() + " is missing.\n\n";
        return;
    }
    Timer timer;
    // bench.json names the differentiated scalar and the parameter blocks.
    const nlohmann::json bench = readJson(sceneDir / "bench.json");
    const std::string parameter = bench.at("derivatives").at(0).at("param");
    auto scene = loadBenchScene(sceneDir / bench.at(sceneField(suite.lighting)).get<std::string>(), s.resolution,
                                bench.at("optimize").get<std::vector<std::string>>());
    const ad::ParamIndex k = scene->parameters().scalarIndex(parameter);
    const Reference reference = suiteReference(*scene, k, suite, s, dir);
    const SuiteRun run{*scene, k, suite, parameter, reference, s, report};
    // The anchor's ladder sets the common time (the geometric middle of its range); the other
    // variants' ladders are placed around that time.
    const size_t anchor = size_t(std::find_if(suite.variants.begin(), suite.variants.end(),
                                              [&](const Variant& v) { return v.name == suite.anchor; }) -
                                 suite.variants.begin());
    std::vector<VariantResult> results(suite.variants.size());
    results[anchor] = measureVariant(run, suite.variants[anchor], s.anchorLadder);
    const double time = std::sqrt(results[anchor].rungs.front().seconds * results[anchor].rungs.back().seconds);
    for (size_t i = 0; i < suite.variants.size(); ++i)
        if (i != anchor)
            results[i] = measureVariant(run, suite.variants[i], matchedScales(run, suite.variants[i], time));
    const Rung steady = measureSteadyState(run, suite.variants[anchor]);
    // Error against time per variant, log-log, with the common time marked by the anchor's point.
    std::vector<Series> series;
    for (size_t i = 0; i < suite.variants.size(); ++i) {
        Series line{suite.variants[i].name, kPlotColours[i % std::size(kPlotColours)], {}, {}, i != anchor};
        for (const LadderPoint& p : results[i].ladder(kMeasures[0]))
            line.x.push_back(p.seconds), line.y.push_back(p.error);
        series.push_back(std::move(line));
    }
    writeTextFile(dir / (suite.name + ".svg"),
                  plotSvg({suite.figure, "seconds per frame", "relative error", true, true}, series));
    const std::string quantity = suite.quantity == Quantity::Forward ? "the image I" : "dI/d`" + parameter + "`";
    std::string commonRatios, steadyRatios;
    const std::string tables =
        equalTimeTable(suite, results, anchor, time, report, commonRatios) + "\n" +
        steadyStateTable(suite, results, steady, suite.variants[anchor].parts.front().spp * steadyScale(s), report,
                         steadyRatios);
    report.summary += "| " + suite.name + " | " + suite.anchor + " | " + commonRatios + " | " + steadyRatios + " |\n";
    report.markdown += "## " + suite.figure + "\n\nScene `" + suite.sceneDir + "/" +
                       bench.at(sceneField(suite.lighting)).get<std::string>() + "`, " + quantity + ", " +
                       std::to_string(s.resolution) + "² pixels; reference PT at " +
                       std::to_string(suite.referenceSpp * s.referenceScale) + " spp (relL2 " +
                       number("%.4f", reference.relativeError) + ", relMSE " + number("%.3g", reference.relativeMse) +
                       "); relMSE ε = " + number("%.3g", reference.mseEpsilon()) +
                       " = (0.1 · mean |I_ref|)²; errors are means over " + std::to_string(s.seeds) + " seeds, " +
                       std::to_string(s.frames) + " frames a run (after " + std::to_string(s.burnIn) +
                       " burn-in frames for ReSTIR); suite time " + number("%.0f", timer.seconds()) + " s.\n\n" +
                       tables + "\n![error against time](" + suite.name + ".svg)\n\n";
    std::fprintf(stderr, "psdr-bench: %s done in %.0f s\n", suite.name.c_str(), timer.seconds());
}

// The suites in run order, each with the group name that selects it with others ("" for none).
std::vector<std::pair<std::string, Suite>> allSuites() {
    std::vector<std::pair<std::string, Suite>> all;
    for (Suite& suite : forwardSuites()) all.emplace_back("equal_time", std::move(suite));
    for (Suite& suite : suites()) all.emplace_back("", std::move(suite));
    for (Suite& suite : componentSuites()) all.emplace_back("components", std::move(suite));
    return all;
}

}  // namespace

void runImageSuites(const SuiteSettings& settings, const std::filesystem::path& dir, Report& report,
                    const std::vector<std::string>& only) {
    for (const auto& [group, suite] : allSuites())
        if (selected(only, suite.name) || (!group.empty() && selected(only, group)))
            runSuite(suite, settings, dir, report);
}

std::string imageMeasureOrder() { return measureOrder(); }

std::vector<std::string> imageSuiteNames() {
    std::vector<std::string> names;
    for (const auto& [group, suite] : allSuites()) {
        if (!group.empty() && std::find(names.begin(), names.end(), group) == names.end()) names.push_back(group);
        names.push_back(suite.name);
    }
    return names;
}

}  // namespace psdr::bench
