#include "bench/image_suites.h"

#include <algorithm>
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
};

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
// Knot, Key and Tree (every term) and on Oxalis (the interior term of a texel).
std::vector<Suite> componentSuites() {
    const std::pair<const char*, GradientTerms> terms[] = {{"interior", kInterior},
                                                           {"primary", GradientTerms{.primary = true}},
                                                           {"pixel", GradientTerms{.pixel = true}},
                                                           {"secondary", GradientTerms{.secondary = true}}};
    auto suite = [](const std::string& scene, const std::string& term, GradientTerms t) {
        return Suite{"components_" + scene + "_" + term,
                     "Component " + term + " of the " + scene + " derivative",
                     scene,
                     t,
                     1024,
                     {{"pt", {options(Method::PT, 1, t)}},
                      {"ris", {options(Method::RIS, 1, t)}},
                      {"restir", {options(Method::ReSTIR, 1, t)}}},
                     "restir"};
    };
    std::vector<Suite> all;
    for (const char* scene : {"knot", "key", "tree"})
        for (const auto& [name, t] : terms) all.push_back(suite(scene, name, t));
    all.push_back(suite("oxalis", "interior", kInterior));
    return all;
}

GradientOptions withReuseWeights(GradientOptions o, ReuseWeights weights) {
    o.restir.weights = weights;
    return o;
}

// Issue 9's forward row: the rendered image of the Knot, Key, Tree and Oxalis, PT vs RIS vs ReSTIR
// (the light-selection noise that ReSTIR's reuse targets, with no derivative on top), and ReSTIR
// with pairwise MIS reuse weights instead of Algorithm 3's (docs/restir.md).
std::vector<Suite> forwardSuites() {
    const GradientOptions restir = options(Method::ReSTIR, 1, kInterior);
    std::vector<Suite> all;
    for (const char* scene : {"knot", "key", "tree", "oxalis"})
        all.push_back({std::string("forward_") + scene,
                       std::string("Forward image of the ") + scene,
                       scene,
                       kInterior,
                       4096,
                       {{"pt", {options(Method::PT, 1, kInterior)}},
                        {"ris", {options(Method::RIS, 1, kInterior)}},
                        {"restir", {restir}},
                        {"restir_pairwise", {withReuseWeights(restir, ReuseWeights::Pairwise)}}},
                       "restir",
                       Quantity::Forward});
    return all;
}

struct Run {
    Image image;
    double seconds;             // wall time per frame
    double storeSeconds = 0.0;  // of which: reservoir store updates and k-d tree builds
    double reuseSeconds = 0.0;  // thread time in neighbour search and merging, per frame
};

// A ReSTIR part runs as a frame sequence (burn-in, then frames reusing the interior and edge
// reservoirs) and is charged the whole sequence's time, burn-in included, per frame; other parts
// need no history and are one timed frame.
Run runPart(DifferentiableScene& scene, ad::ParamIndex k, const GradientOptions& o, Quantity quantity,
            const SuiteSettings& s) {
    const bool forward = quantity == Quantity::Forward;
    if (o.method == Method::ReSTIR) {
        SequenceOptions sequence;
        sequence.frames = s.frames;
        sequence.burnIn = s.burnIn;
        const SequenceResult r =
            forward ? renderSequence(scene, o, sequence) : derivativeSequence(scene, k, o, sequence);
        return {r.last, r.seconds / s.frames, r.storeSeconds / s.frames, r.reuseSeconds / s.frames};
    }
    Timer timer;
    const GradientRenderer renderer(scene);
    Image image = forward ? renderer.render(o).image : renderer.derivativeImage(k, o).image;
    return {std::move(image), timer.seconds()};
}

Run runVariant(DifferentiableScene& scene, ad::ParamIndex k, const Variant& v, Quantity quantity, int sppScale,
               uint64_t seed, const SuiteSettings& s) {
    Run total{Image(s.resolution, s.resolution), 0.0};
    for (GradientOptions o : v.parts) {
        o.spp *= sppScale;
        o.seed = seed;
        const Run part = runPart(scene, k, o, quantity, s);
        for (size_t i = 0; i < part.image.pixelCount(); ++i) total.image[i] += part.image[i];
        total.seconds += part.seconds;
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
        return runPart(scene, k, o, suite.quantity, s).image;
    });
}

struct VariantResult {
    std::vector<int> spp;
    std::vector<LadderPoint> ladder;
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

// The variant at each spp multiplier of its base, over the seeds (one JSON record per run).
VariantResult measureVariant(const SuiteRun& run, const Variant& v, const std::vector<int>& scales) {
    const SuiteSettings& s = run.settings;
    VariantResult result;
    for (int scale : scales) {
        LadderPoint mean{0.0, 0.0};
        for (int seed = 1; seed <= s.seeds; ++seed) {
            const Run r = runVariant(run.scene, run.k, v, run.suite.quantity, scale, uint64_t(seed), s);
            const double error = relativeError(r.image, run.reference.image);
            mean.seconds += r.seconds / s.seeds;
            mean.error += error / s.seeds;
            run.report.record({{"suite", run.suite.name},
                               {"scene", run.suite.sceneDir},
                               {"parameter", run.parameter},
                               {"variant", v.name},
                               {"spp", v.parts.front().spp * scale},
                               {"seed", seed},
                               {"time_s", r.seconds},
                               {"store_s", r.storeSeconds},
                               {"reuse_thread_s", r.reuseSeconds},
                               {"rel_error", error},
                               {"frames", s.frames},
                               {"burn_in", s.burnIn},
                               {"resolution", s.resolution},
                               {"reference_rel_error", run.reference.relativeError}});
        }
        result.spp.push_back(v.parts.front().spp * scale);
        result.ladder.push_back(mean);
    }
    return result;
}

// Spp multipliers whose predicted times (linear in spp from one pilot run at the base spp) are
// the settings' fractions of `time`, so that the ladder brackets the common time; at least two.
std::vector<int> matchedScales(const SuiteRun& run, const Variant& v, double time) {
    const double pilot = runVariant(run.scene, run.k, v, run.suite.quantity, 1, 99, run.settings).seconds;
    std::vector<int> scales;
    for (double fraction : run.settings.matchedFractions) {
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

// The equal-time table of one suite: every variant's ladder, its error at the common time, the
// ratio to the anchor's, and how long it needs to reach the anchor's error.
std::string equalTimeTable(const Suite& suite, const std::vector<VariantResult>& results, size_t anchor, double time,
                           Report& report) {
    const Interpolated anchorError = errorAtTime(results[anchor].ladder, time);
    std::string table = "Common time " + number("%.4f", time) +
                        " s per frame.\n\n"
                        "| variant | spp ladder | s/frame | rel. error | error at common time | error / " +
                        suite.anchor + " | time to " + suite.anchor +
                        "'s error / common time |\n|---|---|---|---|---|---|---|\n";
    std::string ratios;
    for (size_t i = 0; i < results.size(); ++i) {
        const std::vector<LadderPoint>& ladder = results[i].ladder;
        const Interpolated e = errorAtTime(ladder, time);
        if (i != anchor)
            ratios += (ratios.empty() ? "" : ", ") + suite.variants[i].name + " " +
                      number("%.2f", e.value / anchorError.value);
        const Interpolated t = timeForError(ladder, anchorError.value);
        const char* mark = e.extrapolated ? " (extrap.)" : "";
        table += "| " + suite.variants[i].name + " | " +
                 joined(results[i].spp, [](int n) { return std::to_string(n); }) + " | " +
                 joined(ladder, [](const LadderPoint& p) { return number("%.3f", p.seconds); }) + " | " +
                 joined(ladder, [](const LadderPoint& p) { return number("%.4f", p.error); }) + " | " +
                 number("%.4f", e.value) + mark + " | " + number("%.2f", e.value / anchorError.value) + " | " +
                 number("%.2f", t.value / time) + (t.extrapolated ? " (extrap.)" : "") + " |\n";
        report.record({{"suite", suite.name},
                       {"variant", suite.variants[i].name},
                       {"kind", "equal_time"},
                       {"common_time_s", time},
                       {"error_at_common_time", e.value},
                       {"extrapolated", e.extrapolated},
                       {"error_ratio_to_anchor", e.value / anchorError.value},
                       {"anchor", suite.anchor},
                       {"time_to_anchor_error_s", t.value}});
    }
    report.summary += "| " + suite.name + " | " + suite.anchor + " | " + ratios + " |\n";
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
    auto scene = loadBenchScene(sceneDir / bench.at("scene").get<std::string>(), s.resolution,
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
    const double time = std::sqrt(results[anchor].ladder.front().seconds * results[anchor].ladder.back().seconds);
    for (size_t i = 0; i < suite.variants.size(); ++i)
        if (i != anchor)
            results[i] = measureVariant(run, suite.variants[i], matchedScales(run, suite.variants[i], time));
    // Error against time per variant, log-log, with the common time marked by the anchor's point.
    std::vector<Series> series;
    for (size_t i = 0; i < suite.variants.size(); ++i) {
        Series line{suite.variants[i].name, kPlotColours[i % std::size(kPlotColours)], {}, {}, i != anchor};
        for (const LadderPoint& p : results[i].ladder) line.x.push_back(p.seconds), line.y.push_back(p.error);
        series.push_back(std::move(line));
    }
    writeTextFile(dir / (suite.name + ".svg"),
                  plotSvg({suite.figure, "seconds per frame", "relative error", true, true}, series));
    const std::string quantity = suite.quantity == Quantity::Forward ? "the image I" : "dI/d`" + parameter + "`";
    report.markdown +=
        "## " + suite.figure + "\n\nScene `" + suite.sceneDir + "`, " + quantity + ", " + std::to_string(s.resolution) +
        "² pixels; reference PT at " + std::to_string(suite.referenceSpp * s.referenceScale) + " spp (relative error " +
        number("%.4f", reference.relativeError) + "); errors are means over " + std::to_string(s.seeds) +
        " seeds; suite time " + number("%.0f", timer.seconds()) + " s.\n\n" +
        equalTimeTable(suite, results, anchor, time, report) + "\n![error against time](" + suite.name + ".svg)\n\n";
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

std::vector<std::string> imageSuiteNames() {
    std::vector<std::string> names;
    for (const auto& [group, suite] : allSuites()) {
        if (!group.empty() && std::find(names.begin(), names.end(), group) == names.end()) names.push_back(group);
        names.push_back(suite.name);
    }
    return names;
}

}  // namespace psdr::bench
