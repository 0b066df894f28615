// psdr-bench-texture-step: the texture demo's gradient step (data/optimize/texture_demo: ReSTIR,
// 2 spp, 4 candidates, 64x64, a 32x32 texture) through the facade, as texture_step.py takes it
// from Python: render, the L2 loss's dL/dI, backward, a gradient step on the texels, update().
// Prints {"seconds": [...]} (one entry per timed step) for texture_step.py, which alternates the
// two and reports the ratio.
//   psdr-bench-texture-step STEPS
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <psdr/psdr.h>

int main(int argc, char** argv) {
    const int steps = argc == 2 ? std::atoi(argv[1]) : 0;
    if (steps < 1) {
        std::fprintf(stderr, "usage: psdr-bench-texture-step STEPS\n");
        return 2;
    }
    const std::string demo = PSDR_SOURCE_DIR "/data/optimize/texture_demo/";
    psdr::Session truth = psdr::Session::fromFile(demo + "target.json", {});
    psdr::GradientOptions options;
    options.method = psdr::Method::RIS;
    options.spp = 16;
    options.seed = 7;
    options.showProgress = false;
    const psdr::Image target = truth.render(options);

    psdr::Session session = psdr::Session::fromFile(demo + "painting.json", {"canvas.albedo"});
    options.method = psdr::Method::ReSTIR;
    options.spp = 2;
    options.ris.candidates = 4;
    options.seed = 1;
    const auto step = [&] {
        const psdr::Image image = session.render(options);
        const psdr::LossResult loss = psdr::evaluateLoss(psdr::LossType::L2, image, target);
        const psdr::ParameterGradients gradients = session.backward(loss.gradient, options);
        const std::span<const double> g = gradients["canvas.albedo"];
        std::span<float> albedo = session.parameter("canvas.albedo");
        for (size_t i = 0; i < albedo.size(); ++i) albedo[i] = std::clamp(albedo[i] - float(g[i]), 0.0f, 1.0f);
        session.update();
    };
    step();  // the first step allocates the reservoirs
    std::printf("{\"seconds\": [");
    for (int i = 0; i < steps; ++i) {
        const auto start = std::chrono::steady_clock::now();
        step();
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("%s%.6f", i ? ", " : "", seconds);
    }
    std::printf("]}\n");
    return 0;
}
