// psdr-bench-iteration: one point of the scaling bench (scaling_scene.h, gradient_iteration.h) run
// for a chosen number of iterations, so that a profiler (perf record) sees one configuration
// only. Prints each iteration's parts and the medians (docs/scaling.md, "Profile").
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

#include <psdr/core/parallel.h>
#include "bench/scaling/gradient_iteration.h"
#include "bench/scaling/scaling_scene.h"

namespace psdr::scaling {
namespace {

struct Config {
    SceneSize size;
    std::string method = "restir", term = "all";
    int spp = 1, candidates = 4, warmUp = 1, iterations = 5, threads = 0;
};

int run(const Config& c) {
    std::optional<ThreadLimit> limit;
    if (c.threads > 0) limit.emplace(c.threads);
    const DifferentiableScene scene(makeScalingScene(c.size), {"floor.albedo", "occluder.translate"});
    GradientOptions options;
    options.method = parseMethod(c.method);
    options.spp = c.spp;
    options.ris.candidates = c.candidates;
    options.showProgress = false;
    if (c.term != "needed") {
        GradientTerms terms;
        if (!selectGradientTerm(terms, c.term)) throw CLI::ValidationError("--term", "unknown term " + c.term);
        options.terms = terms;
    }
    GradientIteration iteration(scene, options);
    for (int i = 0; i < c.warmUp; ++i) iteration.run();
    std::vector<double> sampling, backward, store, cpu;
    for (int i = 0; i < c.iterations; ++i) {
        const IterationTime t = iteration.run();
        sampling.push_back(t.sampling), backward.push_back(t.backward), store.push_back(t.store), cpu.push_back(t.cpu);
        std::printf("iteration %d: %.1f ms (sampling %.1f, backward %.1f, store %.1f), CPU %.1f ms, %llu rays\n", i,
                    1e3 * t.total(), 1e3 * t.sampling, 1e3 * t.backward, 1e3 * t.store, 1e3 * t.cpu,
                    static_cast<unsigned long long>(t.rays));
    }
    std::printf("median: sampling %.1f, backward %.1f, store %.1f, CPU %.1f ms\n", 1e3 * median(sampling),
                1e3 * median(backward), 1e3 * median(store), 1e3 * median(cpu));
    return 0;
}

}  // namespace
}  // namespace psdr::scaling

int main(int argc, char** argv) {
    CLI::App app("One scaling-bench configuration, for profiling");
    psdr::scaling::Config c;
    app.add_option("--resolution", c.size.resolution, "Camera width = height")->capture_default_str();
    app.add_option("--emitter-triangles", c.size.emitterTriangles)->capture_default_str();
    app.add_option("--mesh-triangles", c.size.meshTriangles)->capture_default_str();
    app.add_option("--method", c.method, "pt | ris | restir")->capture_default_str();
    app.add_option("--term", c.term, "interior | primary | pixel | secondary | all | needed")->capture_default_str();
    app.add_option("--spp", c.spp)->capture_default_str();
    app.add_option("--candidates", c.candidates)->capture_default_str();
    app.add_option("--warm-up", c.warmUp, "Untimed iterations first (they fill ReSTIR's stores)")
        ->capture_default_str();
    app.add_option("--iterations", c.iterations)->capture_default_str();
    app.add_option("--threads", c.threads, "0: all")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    try {
        return psdr::scaling::run(c);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psdr-bench-iteration: %s\n", e.what());
        return 1;
    }
}
