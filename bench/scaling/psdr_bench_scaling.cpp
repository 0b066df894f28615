// psdr-bench-scaling: how the time of one gradient iteration (sampling pass + backward with the
// terms the parameters need; ReSTIR with its store update) grows with the work — image size,
// emitter triangles, mesh triangles, RIS candidates M — for PT, RIS and ReSTIR on procedural
// scenes (scaling_scene.h); ReSTIR's overhead within an iteration; 1 → 2 thread scaling.
// Writes DIR/scaling.json, DIR/scaling.md and one SVG plot per ladder (docs/scaling.md).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <span>

#include <psdr/core/atomic_file.h>
#include <psdr/core/parallel.h>
#include <psdr/core/resources.h>
#include <psdr/core/svg_plot.h>
#include "bench/scaling/fit.h"
#include "bench/scaling/gradient_iteration.h"
#include "bench/scaling/scaling_scene.h"

namespace psdr::scaling {
namespace {

using nlohmann::json;

const Method kMethods[] = {Method::PT, Method::RIS, Method::ReSTIR};

// What an iteration differentiates, and which terms it estimates (default: those the parameters need).
struct Work {
    const char* name;
    std::vector<std::string> parameters;
    std::optional<GradientTerms> terms;
};
// A texture-like block and a geometric one, so every term runs.
const Work kAllTerms{"all", {"floor.albedo", "occluder.translate"}, {}};
// The albedo alone needs only the interior term: light sampling is then all of the cost.
const Work kInterior{"interior", {"floor.albedo"}, {}};
// kAllTerms restricted to one term, to see which term costs what.
const Work kSingleTerms[] = {{"interior", kAllTerms.parameters, GradientTerms{.interior = true}},
                             {"primary", kAllTerms.parameters, GradientTerms{.primary = true}},
                             {"pixel", kAllTerms.parameters, GradientTerms{.pixel = true}},
                             {"secondary", kAllTerms.parameters, GradientTerms{.secondary = true}}};

struct Settings {
    SceneSize base;
    int spp = 1, candidates = 4, warmUp = 1, repeats = 5;
    std::vector<int> resolutions, emitterTriangles, meshTriangles, candidateLadder;
    std::vector<int> termResolutions;  // where the backward pass is timed term by term
};

Settings settingsFor(bool full) {
    Settings s;
    if (!full) {
        s.resolutions = {64, 128, 256, 512};
        s.emitterTriangles = {1, 10, 100, 1000};
        s.meshTriangles = {1000, 10000, 100000, 1000000};
        s.candidateLadder = {1, 2, 4, 8, 16, 32};
        s.termResolutions = {128};
        return s;
    }
    s.repeats = 7;
    s.resolutions = {64, 91, 128, 181, 256, 362, 512};
    s.emitterTriangles = {1, 3, 10, 30, 100, 300, 1000};
    s.meshTriangles = {1000, 3000, 10000, 30000, 100000, 300000, 1000000};
    s.candidateLadder = {1, 2, 4, 8, 16, 32, 64};
    s.termResolutions = {128, 512};
    return s;
}

int activeThreads() { return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)); }

double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double load = 0.0;
    in >> load;
    return load;
}

// One measured configuration.
struct Point {
    std::string ladder;
    std::string work;
    Method method;
    double x;  // the ladder's variable
    SceneSize size;
    int candidates, threads;
    IterationTime time;
};

json toJson(const Point& p, const Settings& s) {
    return {{"ladder", p.ladder},
            {"work", p.work},
            {"method", methodName(p.method)},
            {"x", p.x},
            {"resolution", p.size.resolution},
            {"emitter_triangles", p.size.emitterTriangles},
            {"mesh_triangles", p.size.meshTriangles},
            {"candidates", p.candidates},
            {"threads", p.threads},
            {"spp", s.spp},
            {"seconds", p.time.total()},
            {"sampling_s", p.time.sampling},
            {"backward_s", p.time.backward},
            {"store_s", p.time.store},
            {"reuse_thread_s", p.time.reuseThread},
            {"cpu_s", p.time.cpu}};
}

// "lights" for all terms, "lights_interior" for the interior alone.
std::string ladderName(const std::string& ladder, const Work& work) {
    return &work == &kAllTerms ? ladder : ladder + "_" + work.name;
}

class Runner {
public:
    explicit Runner(const Settings& s) : settings_(s) {}

    // Times every method in `methods` on the scene of `size`; x is the ladder's variable.
    void measure(const std::string& ladder, const Work& work, double x, const SceneSize& size,
                 std::span<const Method> methods, int candidates) {
        const DifferentiableScene scene(makeScalingScene(size), work.parameters);
        for (Method m : methods) {
            GradientOptions options;
            options.method = m;
            options.spp = settings_.spp;
            options.ris.candidates = candidates;
            options.showProgress = false;
            options.terms = work.terms;
            const IterationTime t = medianIteration(scene, options, settings_.warmUp, settings_.repeats);
            points_.push_back({ladder, work.name, m, x, size, candidates, activeThreads(), t});
            std::fprintf(stderr, "[%6.0f s] %-19s %-6s x=%-8g %8.1f ms (sampling %.1f, backward %.1f, store %.1f)\n",
                         clock_.seconds(), ladder.c_str(), methodName(m).c_str(), x, 1e3 * t.total(), 1e3 * t.sampling,
                         1e3 * t.backward, 1e3 * t.store);
        }
    }

    const std::vector<Point>& points() const { return points_; }

private:
    const Settings& settings_;
    std::vector<Point> points_;
    Timer clock_;
};

void runLadders(Runner& runner, const Settings& s) {
    for (int r : s.resolutions) {
        SceneSize size = s.base;
        size.resolution = r;
        runner.measure("image", kAllTerms, double(r) * r, size, kMethods, s.candidates);
    }
    for (const Work* work : {&kAllTerms, &kInterior})
        for (int e : s.emitterTriangles) {
            SceneSize size = s.base;
            size.emitterTriangles = e;
            runner.measure(ladderName("lights", *work), *work, e, size, kMethods, s.candidates);
        }
    for (int t : s.meshTriangles) {
        SceneSize size = s.base;
        size.meshTriangles = t;
        // The x is the occluder's actual triangle count (2n²).
        runner.measure("mesh", kAllTerms, 2.0 * gridSideFor(t) * gridSideFor(t), size, kMethods, s.candidates);
    }
    const Method candidateMethods[] = {Method::RIS, Method::ReSTIR};
    for (const Work* work : {&kAllTerms, &kInterior})
        for (int m : s.candidateLadder)
            runner.measure(ladderName("candidates", *work), *work, m, s.base, candidateMethods, m);
    for (int r : s.termResolutions) {
        SceneSize size = s.base;
        size.resolution = r;
        for (const Work& work : kSingleTerms)
            runner.measure("terms", work, double(r) * r, size, kMethods, s.candidates);
    }
    for (int threads : {1, 2}) {
        const ThreadLimit limit(threads);
        runner.measure("threads", kAllTerms, threads, s.base, kMethods, s.candidates);
    }
}

// The points of one ladder and method, in ladder order.
std::vector<const Point*> select(const std::vector<Point>& points, const std::string& ladder, Method method) {
    std::vector<const Point*> out;
    for (const Point& p : points)
        if (p.ladder == ladder && p.method == method) out.push_back(&p);
    return out;
}

// Wall time, or process CPU time (the work, whatever else runs on the cores).
double secondsOf(const Point& p, bool cpu) { return cpu ? p.time.cpu : p.time.total(); }
const char* clockName(bool cpu) { return cpu ? "CPU" : "wall"; }

struct Fit {
    std::string ladder;
    Method method;
    bool cpu;
    double logLogSlope;
    LineFit line;  // seconds against x
    double ratio;  // time at the largest x over time at the smallest
};

std::vector<Fit> fitLadders(const std::vector<Point>& points) {
    std::vector<Fit> fits;
    for (const char* ladder : {"image", "lights", "lights_interior", "mesh", "candidates", "candidates_interior"})
        for (Method m : kMethods) {
            const std::vector<const Point*> ps = select(points, ladder, m);
            if (ps.size() < 2) continue;
            for (bool cpu : {false, true}) {
                std::vector<double> x, y;
                for (const Point* p : ps) x.push_back(p->x), y.push_back(secondsOf(*p, cpu));
                fits.push_back({ladder, m, cpu, logLogSlope(x, y), fitLine(x, y), y.back() / y.front()});
            }
        }
    return fits;
}

const char* colourOf(Method m) { return m == Method::PT ? "#7f7f7f" : m == Method::RIS ? "#1f5fbf" : "#d9730d"; }

// One series per method and ladder; a second ladder (the interior-only variant) is drawn dashed.
std::string ladderPlot(const std::vector<Point>& points, const std::vector<std::string>& ladders,
                       const PlotAxes& axes) {
    std::vector<Series> series;
    for (const std::string& ladder : ladders)
        for (Method m : kMethods) {
            const std::vector<const Point*> ps = select(points, ladder, m);
            if (ps.empty()) continue;
            const bool variant = ladder != ladders.front();
            Series s{methodName(m) + (variant ? " (" + ps.front()->work + ")" : ""), colourOf(m), {}, {}, variant};
            for (const Point* p : ps) s.x.push_back(p->x), s.y.push_back(1e3 * p->time.total());
            series.push_back(std::move(s));
        }
    return plotSvg(axes, series);
}

std::string format(const char* pattern, double v) {
    char text[64];
    std::snprintf(text, sizeof(text), pattern, v);
    return text;
}

// | x | wall ms per method | CPU ms per method | for one ladder.
std::string ladderTable(const std::vector<Point>& points, const std::string& ladder, const std::string& xName) {
    std::map<double, std::map<Method, const Point*>> rows;
    for (const Point& p : points)
        if (p.ladder == ladder) rows[p.x][p.method] = &p;
    std::string md = "| " + xName +
                     " | PT ms | RIS ms | ReSTIR ms | PT CPU ms | RIS CPU ms | ReSTIR CPU ms |\n"
                     "|---|---|---|---|---|---|---|\n";
    for (const auto& [x, byMethod] : rows) {
        md += "| " + format("%g", x);
        for (bool cpu : {false, true})
            for (Method m : kMethods)
                md += " | " + (byMethod.count(m) ? format("%.1f", 1e3 * secondsOf(*byMethod.at(m), cpu)) : "—");
        md += " |\n";
    }
    return md;
}

std::string fitTable(const std::vector<Fit>& fits, const Settings& s) {
    const double samples = double(s.base.resolution) * s.base.resolution * s.spp;
    std::string md =
        "| ladder | method | clock | log-log slope | time ratio last/first | linear fit: ms at x = 0 | "
        "per unit of x | R² |\n|---|---|---|---|---|---|---|---|\n";
    for (const Fit& f : fits) {
        // Per candidate, the slope is per camera sample (the base film × spp); otherwise per unit.
        const std::string perUnit = f.ladder.starts_with("candidates")
                                        ? format("%.1f ns per candidate·sample", 1e9 * f.line.slope / samples)
                                        : format("%.3g ms", 1e3 * f.line.slope);
        md += "| " + f.ladder + " | " + methodName(f.method) + " | " + clockName(f.cpu) + " | " +
              format("%.3f", f.logLogSlope) + " | " + format("%.2f", f.ratio) + " | " +
              format("%.1f", 1e3 * f.line.intercept) + " | " + perUnit + " | " + format("%.4f", f.line.r2) + " |\n";
    }
    return md;
}

// ReSTIR's parts at the base configuration, next to RIS at the same spp and M.
std::string overheadTable(const std::vector<Point>& points, json& out) {
    const std::vector<const Point*> restir = select(points, "threads", Method::ReSTIR);
    const std::vector<const Point*> ris = select(points, "threads", Method::RIS);
    std::string md =
        "| threads | ReSTIR ms | sampling | backward | store update | reuse (thread s / threads) | "
        "store + reuse share | RIS ms | (ReSTIR − RIS) / ReSTIR |\n|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < restir.size() && i < ris.size(); ++i) {
        const IterationTime& t = restir[i]->time;
        const double reuse = t.reuseThread / restir[i]->threads, share = (t.store + reuse) / t.total();
        const double overRis = (t.total() - ris[i]->time.total()) / t.total();
        out.push_back(
            {{"threads", restir[i]->threads}, {"store_and_reuse_share", share}, {"restir_minus_ris_share", overRis}});
        md += "| " + std::to_string(restir[i]->threads) + " | " + format("%.1f", 1e3 * t.total()) + " | " +
              format("%.1f", 1e3 * t.sampling) + " | " + format("%.1f", 1e3 * t.backward) + " | " +
              format("%.1f", 1e3 * t.store) + " | " + format("%.1f", 1e3 * reuse) + " | " +
              format("%.1f %%", 100 * share) + " | " + format("%.1f", 1e3 * ris[i]->time.total()) + " | " +
              format("%.1f %%", 100 * overRis) + " |\n";
    }
    return md;
}

std::string threadTable(const std::vector<Point>& points, json& out) {
    std::string md =
        "| method | 1 thread ms | 2 threads ms | speed-up | 1 thread CPU ms | 2 threads CPU ms | CPU ratio |\n"
        "|---|---|---|---|---|---|---|\n";
    for (Method m : kMethods) {
        const std::vector<const Point*> ps = select(points, "threads", m);
        if (ps.size() != 2) continue;
        const double speedup = ps[0]->time.total() / ps[1]->time.total(), cpuRatio = ps[1]->time.cpu / ps[0]->time.cpu;
        out.push_back({{"method", methodName(m)}, {"speedup_1_to_2", speedup}, {"cpu_ratio_2_over_1", cpuRatio}});
        md += "| " + methodName(m) + " | " + format("%.1f", 1e3 * ps[0]->time.total()) + " | " +
              format("%.1f", 1e3 * ps[1]->time.total()) + " | " + format("%.2f", speedup) + " | " +
              format("%.1f", 1e3 * ps[0]->time.cpu) + " | " + format("%.1f", 1e3 * ps[1]->time.cpu) + " | " +
              format("%.2f", cpuRatio) + " |\n";
    }
    return md;
}

// Backward time of each term alone next to all terms in one pass (the image ladder's point).
std::string termTable(const std::vector<Point>& points) {
    std::map<std::pair<double, Method>, std::vector<const Point*>> rows;
    for (const Point& p : points)
        if (p.ladder == "terms") rows[{p.x, p.method}].push_back(&p);
    std::string md =
        "| pixels | method | interior | primary | pixel | secondary | sum | all terms in one pass |\n"
        "|---|---|---|---|---|---|---|---|\n";
    for (const auto& [key, terms] : rows) {
        const auto& [pixels, method] = key;
        double sum = 0.0;
        md += "| " + format("%g", pixels) + " | " + methodName(method);
        for (const Point* p : terms) md += " | " + format("%.1f", 1e3 * p->time.backward), sum += p->time.backward;
        md += " | " + format("%.1f", 1e3 * sum);
        for (const Point* together : select(points, "image", method))
            if (together->x == pixels) md += " | " + format("%.1f", 1e3 * together->time.backward);
        md += " |\n";
    }
    return md;
}

struct LadderView {
    std::vector<std::string> ladders;  // the first is the headline, the others are drawn dashed
    const char* xName;
    PlotAxes axes;
};

const LadderView kViews[] = {
    {{"image"}, "pixels", {"Time per gradient iteration vs image size", "pixels", "ms per iteration", true, true}},
    {{"lights", "lights_interior"},
     "emitter triangles",
     {"Time per gradient iteration vs emitter triangles", "emitter triangles", "ms per iteration", true, true}},
    {{"mesh"},
     "occluder triangles",
     {"Time per gradient iteration vs occluder triangles", "occluder triangles", "ms per iteration", true, true}},
    {{"candidates", "candidates_interior"},
     "RIS candidates M",
     {"Time per gradient iteration vs RIS candidates M", "candidates M", "ms per iteration", false, false}},
};

void writeReport(const std::filesystem::path& out, const std::string& mode, const Settings& s,
                 const std::vector<Point>& points, double loadBefore, double loadAfter, double seconds) {
    std::filesystem::create_directories(out);
    json j = {{"mode", mode},
              {"spp", s.spp},
              {"base_candidates", s.candidates},
              {"repeats", s.repeats},
              {"base",
               {{"resolution", s.base.resolution},
                {"emitter_triangles", s.base.emitterTriangles},
                {"mesh_triangles", s.base.meshTriangles}}},
              {"parameters", kAllTerms.parameters},
              {"load_average_before", loadBefore},
              {"load_average_after", loadAfter},
              {"wall_seconds", seconds},
              {"points", json::array()},
              {"fits", json::array()},
              {"restir_overhead", json::array()},
              {"thread_scaling", json::array()}};
    for (const Point& p : points) j["points"].push_back(toJson(p, s));
    const std::vector<Fit> fits = fitLadders(points);
    for (const Fit& f : fits)
        j["fits"].push_back({{"ladder", f.ladder},
                             {"method", methodName(f.method)},
                             {"loglog_slope", f.logLogSlope},
                             {"intercept_s", f.line.intercept},
                             {"slope_s_per_x", f.line.slope},
                             {"r2", f.line.r2},
                             {"ratio_last_first", f.ratio},
                             {"clock", clockName(f.cpu)}});

    std::string md = "# psdr-bench-scaling " + mode + "\n\n" + format("%g spp, ", s.spp) +
                     format("base %g², ", s.base.resolution) +
                     format("%g emitter triangles, ", s.base.emitterTriangles) +
                     format("%g occluder triangles, ", s.base.meshTriangles) + format("M = %g; ", s.candidates) +
                     format("median of %g iterations; ", s.repeats) + format("load average %.1f before, ", loadBefore) +
                     format("%.1f after; ", loadAfter) + format("%.0f s.\n\n", seconds);
    for (const LadderView& v : kViews) {
        const std::string& name = v.ladders.front();
        md += "## " + name + "\n\n![" + name + "](" + name + ".svg)\n\n";
        for (const std::string& ladder : v.ladders)
            md += ladder + ":\n\n" + ladderTable(points, ladder, v.xName) + "\n";
        writeTextFile(out / (name + ".svg"), ladderPlot(points, v.ladders, v.axes));
    }
    md += "## Fits\n\n" + fitTable(fits, s) + "\n## ReSTIR overhead\n\n" + overheadTable(points, j["restir_overhead"]) +
          "\nBackward ms per term alone (base scene at each pixel count):\n\n" + termTable(points) +
          "\n## Threads\n\n" + threadTable(points, j["thread_scaling"]);
    writeTextFile(out / "scaling.md", md);
    writeTextFile(out / "scaling.json", j.dump(2) + "\n");
}

int runBench(bool full, const std::filesystem::path& out) {
    const Settings settings = settingsFor(full);
    const double loadBefore = loadAverage();
    Timer timer;
    Runner runner(settings);
    runLadders(runner, settings);
    writeReport(out, full ? "full" : "quick", settings, runner.points(), loadBefore, loadAverage(), timer.seconds());
    std::fprintf(stderr, "wrote %s/scaling.md, scaling.json and the plots in %.0f s\n", out.string().c_str(),
                 timer.seconds());
    return 0;
}

}  // namespace
}  // namespace psdr::scaling

int main(int argc, char** argv) {
    CLI::App app{
        "psdr-bench-scaling: time per gradient iteration against image size, lights, mesh size, RIS candidates"};
    bool quick = false, full = false;
    std::filesystem::path out = "out/scaling";
    app.add_flag("--quick", quick, "A few minutes on 2 cores (the default)");
    app.add_flag("--full", full, "Denser ladders and more repeats");
    app.add_option("--out", out, "Output directory (scaling.json, scaling.md, *.svg)")->capture_default_str();
    try {
        app.parse(argc, argv);
        if (quick && full) throw CLI::ValidationError("--quick and --full exclude each other");
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return psdr::scaling::runBench(full, out);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psdr-bench-scaling: %s\n", e.what());
        return 1;
    }
}
