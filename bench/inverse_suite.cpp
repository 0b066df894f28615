#include "bench/inverse_suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <psdr/apps/optimize/optimization_loop.h>
#include <psdr/core/resources.h>

namespace psdr::bench {
namespace {

struct Comparison {
    std::string suite, scene, figure;  // scene: folder under data/scenes/paper
};

const std::vector<Comparison>& comparisons() {
    static const std::vector<Comparison> all = {
        {"inverse_oxalis", "oxalis", "Fig. 1: texture, two bright spots and a dim fill"},
        {"inverse_painting", "painting", "Fig. 11: texture, room lit through a door ajar"},
        {"inverse_kitty", "kitty", "Fig. 12: texture, backlit by an environment map, 8 views"},
        {"inverse_octagon", "octagon", "Fig. 13: shape from the shadows of 17 spots, 9 views"},
        {"inverse_worldmap", "worldmap", "Fig. 14: relief lit through a window, 6 views"},
    };
    return all;
}

struct Run {
    double seconds;     // the loop's steps, burn-in included (loading and targets excluded)
    double startError;  // parameter RMSE before the first update
    double error;       // after the last
};

Run optimize(OptimizationConfig config, Method method, int spp, int iterations, uint64_t seed,
             const std::filesystem::path& cache) {
    config.render.method = method;
    config.render.spp = spp;
    config.render.seed = seed;
    config.render.showProgress = false;
    config.iterations = iterations;
    if (method != Method::ReSTIR) config.burnIn = 0;
    OptimizationLoop loop(std::move(config), cache);
    Timer timer;
    while (!loop.finished()) loop.step();
    return {timer.seconds(), loop.history().front().paramError.value_or(NAN), loop.parameterError().value_or(NAN)};
}

void runComparison(const Comparison& c, const InverseSettings& s, const std::filesystem::path& dir, Report& report,
                   std::string& table) {
    OptimizationConfig config = readOptimizationConfig(std::filesystem::path(PSDR_SOURCE_DIR) / "data/scenes/paper" /
                                                       c.scene / "optimize.json");
    config.resolution = glm::ivec2(s.resolution);
    const int iterations = std::max(1, int(std::lround(config.iterations * s.iterationScale)));
    // Targets depend on the seed; each seed's are rendered once and shared by the three methods.
    auto cache = [&](int seed) {
        return dir / ("inverse_" + c.scene + "_" + std::to_string(s.resolution)) / std::to_string(seed);
    };

    std::map<Method, std::vector<Run>> runs;
    std::map<Method, int> spp;
    auto runSeeds = [&](Method method, int samples) {
        spp[method] = samples;
        for (int seed = 1; seed <= s.seeds; ++seed) {
            const Run& r =
                runs[method].emplace_back(optimize(config, method, samples, iterations, uint64_t(seed), cache(seed)));
            std::fprintf(stderr, "psdr-bench: %s seed %d %s (%d spp) %.1f s, error %.4f\n", c.suite.c_str(), seed,
                         methodName(method).c_str(), samples, r.seconds, r.error);
        }
    };
    runSeeds(Method::ReSTIR, config.render.spp);
    double budget = 0.0;
    for (const Run& r : runs[Method::ReSTIR]) budget += r.seconds / s.seeds;
    for (Method method : {Method::PT, Method::RIS}) {
        // Baselines scale (about) linearly in spp; calibrate from a short 1-spp run.
        const int probe = std::min(iterations, 5);
        const double perIteration = optimize(config, method, 1, probe, 1, cache(1)).seconds / probe;
        runSeeds(method, unitsFitting(budget / iterations, perIteration));
    }

    std::map<Method, double> meanError, meanSeconds;
    for (auto& [method, list] : runs) {
        for (size_t i = 0; i < list.size(); ++i) {
            meanError[method] += list[i].error / double(list.size());
            meanSeconds[method] += list[i].seconds / double(list.size());
            report.record({{"suite", c.suite},
                           {"scene", c.scene},
                           {"method", methodName(method)},
                           {"seed", i + 1},
                           {"spp", spp[method]},
                           {"iterations", iterations},
                           {"resolution", s.resolution},
                           {"seconds", list[i].seconds},
                           {"start_param_error", list[i].startError},
                           {"param_error", list[i].error}});
        }
    }
    for (Method method : {Method::PT, Method::RIS, Method::ReSTIR}) {
        char line[320];
        std::snprintf(line, sizeof line, "| %s | %s | %d | %d | %.1f | %.4f | %.4f | %.2f |\n", c.figure.c_str(),
                      methodName(method).c_str(), spp[method], iterations, meanSeconds[method],
                      runs[method].front().startError, meanError[method],
                      meanError[method] / meanError[Method::ReSTIR]);
        table += line;
    }
}

}  // namespace

const std::vector<std::string>& inverseSuiteNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const Comparison& c : comparisons()) n.push_back(c.suite);
        return n;
    }();
    return names;
}

void runInverseSuites(const InverseSettings& s, const std::filesystem::path& dir, Report& report,
                      const std::vector<std::string>& only) {
    std::string table =
        "| comparison | method | spp | iterations | s (mean) | start error | final error (mean) | error / ReSTIR |\n"
        "|---|---|---|---|---|---|---|---|\n";
    bool any = false;
    for (const Comparison& c : comparisons())
        if (selected(only, c.suite)) {
            runComparison(c, s, dir, report, table);
            any = true;
        }
    if (!any) return;
    report.markdown +=
        "## Inverse rendering at equal time (paper §8.2)\n\n"
        "Each `data/scenes/paper/<scene>/optimize.json` run as written with ReSTIR (1 spp, 4 candidates, "
        "its burn-in), and with PT and RIS at the spp that make a run take about as long (calibrated "
        "from a 1-spp run), same optimiser, learning rate and iterations. Error: RMSE of the "
        "parameters against the target scene's after the last iteration, mean over " +
        std::to_string(s.seeds) + " seeds (each seed its own targets); " + std::to_string(s.resolution) +
        "² views.\n\n" + table + "\n";
}

}  // namespace psdr::bench
