// The gradient of an L2 loss with respect to any parameter (a texture, an emitter's radiance, a
// shape's translation or vertices), in the form a research user writes it: load, choose
// parameters, render, give dL/dI, read dL/dθ, take a step. The default options estimate every
// term the parameter needs (the boundary terms too, when it moves geometry).
#include <cstdio>

#include <psdr/core/error.h>
#include <psdr/core/loss.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: gradient_step SCENE.json PARAMETER   (e.g. painting.json canvas.albedo)\n");
        return 2;
    }
    try {
        psdr::DifferentiableScene scene(psdr::loadScene(argv[1]), {argv[2]});
        psdr::GradientOptions options;
        options.method = psdr::Method::RIS;
        options.spp = 4;
        options.showProgress = false;
        const psdr::GradientRenderer renderer(scene);

        const psdr::Image image = renderer.render(options).image;                    // sampling pass
        const psdr::Image target(image.width(), image.height(), psdr::Color(0.2f));  // your target
        const psdr::LossResult loss = psdr::evaluateLoss(psdr::LossType::L2, image, target);
        const std::vector<double> gradient = renderer.backward(loss.gradient, options).gradient;

        std::vector<float> theta = scene.parameterValues();                          // one SGD step
        for (size_t i = 0; i < theta.size(); ++i) theta[i] -= float(1e3 * gradient[i]);
        scene.setParameterValues(theta);
        std::printf("loss %.6g, %zu parameters, |dL/dθ|_1 = %.6g\n", loss.value, gradient.size(),
                    [&] { double s = 0; for (double g : gradient) s += std::abs(g); return s; }());
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "gradient_step: %s\n", e.what());
        return 1;
    }
    return 0;
}
