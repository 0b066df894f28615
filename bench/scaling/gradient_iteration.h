// One gradient iteration as an optimisation step runs it (apps/optimize/optimization_loop.cpp,
// without the parameter update): the sampling pass, the loss, the backward pass with the terms
// the parameters need and, for ReSTIR, the update of the interior and edge stores that the next
// iteration reuses. Timed in parts, so ReSTIR's overhead can be told from the rest.
#pragma once
#include <vector>

#include <psdr/geometry/differentiable_scene.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>
#include <psdr/integrators/pipeline/reservoir_history.h>

namespace psdr::scaling {

struct IterationTime {
    double sampling = 0.0;     // wall seconds of the sampling pass (ReSTIR: with reuse)
    double backward = 0.0;     // the differentiable pass, all needed terms
    double store = 0.0;        // ReSTIR store update and k-d tree rebuilds
    double reuseThread = 0.0;  // thread seconds of neighbour search and merging in the sampling pass
    // Process CPU seconds of the whole iteration: the work, less sensitive than wall time to other
    // processes sharing the cores (they delay this one's threads but do not add to its CPU time).
    double cpu = 0.0;
    uint64_t rays = 0;  // traced by the sampling and the differentiable pass
    double total() const { return sampling + backward + store; }
};

// Successive iterations on a static scene; ReSTIR reuses the reservoirs of the previous call.
class GradientIteration {
public:
    GradientIteration(const DifferentiableScene& scene, const GradientOptions& options);
    IterationTime run();

private:
    const DifferentiableScene& scene_;
    GradientOptions options_;
    Image target_;
    ReservoirHistory reservoirs_;
    PathChoices choices_;
};

// The part-wise median over `repeats` timed iterations after `warmUp` untimed ones (which also
// fill ReSTIR's stores, so every timed iteration reuses).
IterationTime medianIteration(const DifferentiableScene& scene, const GradientOptions& options, int warmUp,
                              int repeats);

double median(std::vector<double> values);

}  // namespace psdr::scaling
