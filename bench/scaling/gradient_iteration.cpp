#include "bench/scaling/gradient_iteration.h"

#include <time.h>

#include <algorithm>

#include <psdr/core/loss.h>
#include <psdr/core/resources.h>

namespace psdr::scaling {
namespace {

double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

GradientIteration::GradientIteration(const DifferentiableScene& scene, const GradientOptions& options)
    : scene_(scene), options_(options) {
    const Camera& camera = scene.scene().cameras.at(size_t(options.camera));
    target_ = Image(camera.width(), camera.height(), Color(0.1f));
    if (options.method == Method::ReSTIR)
        reservoirs_ = ReservoirHistory::forCamera(scene.scene(), options.camera, options.spp);
}

IterationTime GradientIteration::run() {
    const bool reuses = options_.method == Method::ReSTIR;
    const GradientRenderer renderer(scene_);
    IterationTime time;
    const double cpuStart = processCpuSeconds();
    Timer timer;
    ReservoirPass pass = reuses ? reservoirs_.pass(0) : ReservoirPass{};
    pass.choices = &choices_;
    const RenderResult image = renderer.render(options_, pass);
    time.sampling = timer.seconds();
    time.reuseThread = image.reuseSeconds;
    timer.reset();
    const LossResult loss = evaluateLoss(LossType::L2, image.image, target_);
    time.rays = image.rays + renderer.backward(loss.gradient, options_, pass).rays;
    time.backward = timer.seconds();
    if (reuses) {
        timer.reset();
        reservoirs_.keep(0);
        reservoirs_.update(scene_.scene(), nullptr);
        time.store = timer.seconds();
    }
    ++options_.frame;
    time.cpu = processCpuSeconds() - cpuStart;
    return time;
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n == 0 ? 0.0 : n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

IterationTime medianIteration(const DifferentiableScene& scene, const GradientOptions& options, int warmUp,
                              int repeats) {
    GradientIteration iteration(scene, options);
    for (int i = 0; i < warmUp; ++i) iteration.run();
    std::vector<double> sampling, backward, store, reuse, cpu;
    for (int i = 0; i < repeats; ++i) {
        const IterationTime t = iteration.run();
        sampling.push_back(t.sampling);
        backward.push_back(t.backward);
        store.push_back(t.store);
        reuse.push_back(t.reuseThread);
        cpu.push_back(t.cpu);
    }
    return {median(sampling), median(backward), median(store), median(reuse), median(cpu)};
}

}  // namespace psdr::scaling
