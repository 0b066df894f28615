// The gradient of an L2 loss with respect to any parameter (a texture, an emitter's radiance, a
// shape's translation or vertices), in the form a research user writes it: load, choose
// parameters, render, give dL/dI, read dL/dθ by name, take a step. The default options estimate
// every term the parameter needs (the boundary terms too, when it moves geometry).
#include <cmath>
#include <cstdio>
#include <psdr/psdr.h>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: gradient_step SCENE.json PARAMETER   (e.g. box.json box.translate)\n");
        return 2;
    }
    try {
        psdr::Session session = psdr::Session::fromFile(argv[1], {argv[2]});
        psdr::GradientOptions options;
        options.method = psdr::Method::RIS;
        options.spp = 4;
        options.showProgress = false;

        const psdr::Image image = session.render(options);                           // sampling pass
        const psdr::Image target(image.width(), image.height(), psdr::Color(0.2f));  // your target
        const psdr::LossResult loss = psdr::evaluateLoss(psdr::LossType::L2, image, target);
        const psdr::ParameterGradients gradient = session.backward(loss.gradient, options);

        std::span<float> theta = session.parameter(argv[2]);  // one SGD step
        const std::span<const double> dL = gradient[argv[2]];
        double norm = 0.0;
        for (size_t i = 0; i < theta.size(); ++i) {
            theta[i] -= float(1e3 * dL[i]);
            norm += std::abs(dL[i]);
        }
        session.update();
        std::printf("loss %.6g, %zu parameters, |dL/dθ|_1 = %.6g\n", loss.value, dL.size(), norm);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "gradient_step: %s\n", e.what());
        return 1;
    }
    return 0;
}
