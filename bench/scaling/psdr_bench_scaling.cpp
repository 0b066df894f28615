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

#include "bench/scaling/fit.h"
#include "bench/scaling/gradient_iteration.h"
#include "bench/scaling/scaling_scene.h"
#include "bench/scaling/svg_plot.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/resources.h"

namespace psdr::scaling {
namespace {

using nlohmann::json;

const Method kMethods[] = {Method::PT, Method::RIS, Method::ReSTIR};
// The differentiated parameters: a texture-like block and a geometric one, so every term runs.
const std::vector<std::string> kParameters = {"floor.albedo", "occluder.translate"};

struct Settings {
    SceneSize base;
    int spp = 1, candidates = 4, warmUp = 1, repeats = 3;
    std::vector<int> resolutions, emitterTriangles, meshTriangles, candidateLadder;
};

Settings settingsFor(bool full) {
    Settings s;
    if (!full) {
        s.resolutions = {64, 128, 256, 512};
        s.emitterTriangles = {1, 10, 100, 1000};
        s.meshTriangles = {1000, 10000, 100000, 1000000};
        s.candidateLadder = {1, 2, 4, 8, 16, 32};
        return s;
    }
    s.repeats = 5;
    s.resolutions = {64, 91, 128, 181, 256, 362, 512};
    s.emitterTriangles = {1, 3, 10, 30, 100, 300, 1000};
    s.meshTriangles = {1000, 3000, 10000, 30000, 100000, 300000, 1000000};
    s.candidateLadder = {1, 2, 4, 8, 16, 32, 64};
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
    Method method;
    double x;  // the ladder's variable
    SceneSize size;
    int candidates, threads;
    IterationTime time;
};

json toJson(const Point& p, const Settings& s) {
    return {{"ladder", p.ladder}, {"method", methodName(p.method)}, {"x", p.x},
            {"resolution", p.size.resolution}, {"emitter_triangles", p.size.emitterTriangles},
            {"mesh_triangles", p.size.meshTriangles}, {"candidates", p.candidates}, {"threads", p.threads},
            {"spp", s.spp}, {"seconds", p.time.total()}, {"sampling_s", p.time.sampling}, {"backward_s", p.time.backward},
            {"store_s", p.time.store}, {"reuse_thread_s", p.time.reuseThread}};
}

class Runner {
public:
    explicit Runner(const Settings& s) : settings_(s) {}

    // Times every method in `methods` on the scene of `size`; x is the ladder's variable.
    void measure(const std::string& ladder, double x, const SceneSize& size, std::span<const Method> methods,
                 int candidates) {
        const DifferentiableScene scene(makeScalingScene(size), kParameters);
        for (Method m : methods) {
            GradientOptions options;
            options.method = m;
            options.spp = settings_.spp;
            options.ris.candidates = candidates;
            options.showProgress = false;
            options.terms = neededGradientTerms(scene.parameters());
            const IterationTime t = medianIteration(scene, options, settings_.warmUp, settings_.repeats);
            points_.push_back({ladder, m, x, size, candidates, activeThreads(), t});
            std::fprintf(stderr, "[%6.0f s] %-10s %-6s x=%-8g %8.1f ms (sampling %.1f, backward %.1f, store %.1f)\n",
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
        runner.measure("image", double(r) * r, size, kMethods, s.candidates);
    }
    for (int e : s.emitterTriangles) {
        SceneSize size = s.base;
        size.emitterTriangles = e;
        runner.measure("lights", e, size, kMethods, s.candidates);
    }
    for (int t : s.meshTriangles) {
        SceneSize size = s.base;
        size.meshTriangles = t;
        // The x is the occluder's actual triangle count (2n²), plus the floor's 2.
        runner.measure("mesh", 2.0 * gridSideFor(t) * gridSideFor(t), size, kMethods, s.candidates);
    }
    const Method candidateMethods[] = {Method::RIS, Method::ReSTIR};
    for (int m : s.candidateLadder) runner.measure("candidates", m, s.base, candidateMethods, m);
    for (int threads : {1, 2}) {
        const ThreadLimit limit(threads);
        runner.measure("threads", threads, s.base, kMethods, s.candidates);
    }
}

// The points of one ladder and method, in ladder order.
std::vector<const Point*> select(const std::vector<Point>& points, const std::string& ladder, Method method) {
    std::vector<const Point*> out;
    for (const Point& p : points)
        if (p.ladder == ladder && p.method == method) out.push_back(&p);
    return out;
}

struct Fit {
    std::string ladder;
    Method method;
    double logLogSlope;
    LineFit line;  // seconds against x
    double ratio;  // time at the largest x over time at the smallest
};

std::vector<Fit> fitLadders(const std::vector<Point>& points) {
    std::vector<Fit> fits;
    for (const char* ladder : {"image", "lights", "mesh", "candidates"})
        for (Method m : kMethods) {
            const std::vector<const Point*> ps = select(points, ladder, m);
            if (ps.size() < 2) continue;
            std::vector<double> x, y;
            for (const Point* p : ps) x.push_back(p->x), y.push_back(p->time.total());
            fits.push_back({ladder, m, logLogSlope(x, y), fitLine(x, y), y.back() / y.front()});
        }
    return fits;
}

const char* colourOf(Method m) { return m == Method::PT ? "#7f7f7f" : m == Method::RIS ? "#1f5fbf" : "#d9730d"; }

std::string ladderPlot(const std::vector<Point>& points, const std::string& ladder, const PlotAxes& axes) {
    std::vector<Series> series;
    for (Method m : kMethods) {
        const std::vector<const Point*> ps = select(points, ladder, m);
        if (ps.empty()) continue;
        Series s{methodName(m), colourOf(m), {}, {}};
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

// | x | PT ms | RIS ms | ReSTIR ms | for one ladder.
std::string ladderTable(const std::vector<Point>& points, const std::string& ladder, const std::string& xName) {
    std::map<double, std::map<Method, double>> rows;
    for (const Point& p : points)
        if (p.ladder == ladder) rows[p.x][p.method] = p.time.total();
    std::string md = "| " + xName + " | PT ms | RIS ms | ReSTIR ms |\n|---|---|---|---|\n";
    for (const auto& [x, byMethod] : rows) {
        md += "| " + format("%g", x);
        for (Method m : kMethods) md += " | " + (byMethod.count(m) ? format("%.1f", 1e3 * byMethod.at(m)) : "—");
        md += " |\n";
    }
    return md;
}

std::string fitTable(const std::vector<Fit>& fits, const Settings& s) {
    const double samples = double(s.base.resolution) * s.base.resolution * s.spp;
    std::string md = "| ladder | method | log-log slope | time ratio last/first | linear fit: ms at x = 0 | per unit of x | R² |\n"
                     "|---|---|---|---|---|---|---|\n";
    for (const Fit& f : fits) {
        // Per candidate, the slope is per camera sample (the base film × spp); otherwise per unit.
        const std::string perUnit = f.ladder == "candidates" ? format("%.1f ns per candidate·sample", 1e9 * f.line.slope / samples)
                                                             : format("%.3g ms", 1e3 * f.line.slope);
        md += "| " + f.ladder + " | " + methodName(f.method) + " | " + format("%.3f", f.logLogSlope) + " | " +
              format("%.2f", f.ratio) + " | " + format("%.1f", 1e3 * f.line.intercept) + " | " + perUnit + " | " +
              format("%.4f", f.line.r2) + " |\n";
    }
    return md;
}

// ReSTIR's parts at the base configuration, next to RIS at the same spp and M.
std::string overheadTable(const std::vector<Point>& points, json& out) {
    const std::vector<const Point*> restir = select(points, "threads", Method::ReSTIR);
    const std::vector<const Point*> ris = select(points, "threads", Method::RIS);
    std::string md = "| threads | ReSTIR ms | sampling | backward | store update | reuse (thread s / threads) | "
                     "store + reuse share | RIS ms | (ReSTIR − RIS) / ReSTIR |\n|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < restir.size() && i < ris.size(); ++i) {
        const IterationTime& t = restir[i]->time;
        const double reuse = t.reuseThread / restir[i]->threads, share = (t.store + reuse) / t.total();
        const double overRis = (t.total() - ris[i]->time.total()) / t.total();
        out.push_back({{"threads", restir[i]->threads}, {"store_and_reuse_share", share}, {"restir_minus_ris_share", overRis}});
        md += "| " + std::to_string(restir[i]->threads) + " | " + format("%.1f", 1e3 * t.total()) + " | " +
              format("%.1f", 1e3 * t.sampling) + " | " + format("%.1f", 1e3 * t.backward) + " | " +
              format("%.1f", 1e3 * t.store) + " | " + format("%.1f", 1e3 * reuse) + " | " + format("%.1f %%", 100 * share) +
              " | " + format("%.1f", 1e3 * ris[i]->time.total()) + " | " + format("%.1f %%", 100 * overRis) + " |\n";
    }
    return md;
}

std::string threadTable(const std::vector<Point>& points, json& out) {
    std::string md = "| method | 1 thread ms | 2 threads ms | speed-up |\n|---|---|---|---|\n";
    for (Method m : kMethods) {
        const std::vector<const Point*> ps = select(points, "threads", m);
        if (ps.size() != 2) continue;
        const double speedup = ps[0]->time.total() / ps[1]->time.total();
        out.push_back({{"method", methodName(m)}, {"speedup_1_to_2", speedup}});
        md += "| " + methodName(m) + " | " + format("%.1f", 1e3 * ps[0]->time.total()) + " | " +
              format("%.1f", 1e3 * ps[1]->time.total()) + " | " + format("%.2f", speedup) + " |\n";
    }
    return md;
}

struct LadderView {
    const char* ladder;
    const char* xName;
    PlotAxes axes;
};

const LadderView kViews[] = {
    {"image", "pixels", {"Time per gradient iteration vs image size", "pixels", "ms per iteration", true, true}},
    {"lights", "emitter triangles", {"... vs emitter triangles", "emitter triangles", "ms per iteration", true, true}},
    {"mesh", "occluder triangles", {"... vs occluder triangles", "occluder triangles", "ms per iteration", true, true}},
    {"candidates", "RIS candidates M", {"... vs RIS candidates M", "candidates M", "ms per iteration", false, false}},
};

void writeReport(const std::filesystem::path& out, const std::string& mode, const Settings& s,
                 const std::vector<Point>& points, double loadBefore, double loadAfter, double seconds) {
    std::filesystem::create_directories(out);
    json j = {{"mode", mode}, {"spp", s.spp}, {"base_candidates", s.candidates}, {"repeats", s.repeats},
              {"base", {{"resolution", s.base.resolution}, {"emitter_triangles", s.base.emitterTriangles},
                        {"mesh_triangles", s.base.meshTriangles}}},
              {"parameters", kParameters}, {"load_average_before", loadBefore}, {"load_average_after", loadAfter},
              {"wall_seconds", seconds}, {"points", json::array()}, {"fits", json::array()},
              {"restir_overhead", json::array()}, {"thread_scaling", json::array()}};
    for (const Point& p : points) j["points"].push_back(toJson(p, s));
    const std::vector<Fit> fits = fitLadders(points);
    for (const Fit& f : fits)
        j["fits"].push_back({{"ladder", f.ladder}, {"method", methodName(f.method)}, {"loglog_slope", f.logLogSlope},
                             {"intercept_s", f.line.intercept}, {"slope_s_per_x", f.line.slope}, {"r2", f.line.r2},
                             {"ratio_last_first", f.ratio}});

    std::string md = "# psdr-bench-scaling " + mode + "\n\n" + format("%d spp, ", s.spp) +
                     format("base %d², ", s.base.resolution) + format("%d emitter triangles, ", s.base.emitterTriangles) +
                     format("%d occluder triangles, ", s.base.meshTriangles) + format("M = %d; ", s.candidates) +
                     format("median of %d iterations; ", s.repeats) + format("load average %.1f before, ", loadBefore) +
                     format("%.1f after; ", loadAfter) + format("%.0f s.\n\n", seconds);
    for (const LadderView& v : kViews) {
        md += "## " + std::string(v.ladder) + "\n\n![" + v.ladder + "](" + v.ladder + ".svg)\n\n" +
              ladderTable(points, v.ladder, v.xName) + "\n";
        writeTextFile(out / (std::string(v.ladder) + ".svg"), ladderPlot(points, v.ladder, v.axes));
    }
    md += "## Fits\n\n" + fitTable(fits, s) + "\n## ReSTIR overhead\n\n" + overheadTable(points, j["restir_overhead"]) +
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
    CLI::App app{"psdr-bench-scaling: time per gradient iteration against image size, lights, mesh size, RIS candidates"};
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
