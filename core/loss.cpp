#include <psdr/core/loss.h>

#include <cmath>
#include <psdr/core/error.h>

namespace psdr {

LossType parseLoss(const std::string& name) {
    if (name == "l1") return LossType::L1;
    if (name == "l2") return LossType::L2;
    fail("", "loss", "unknown loss '" + name + "' (expected l1 or l2)");
}

LossResult evaluateLoss(LossType type, const Image& image, const Image& target, const Image& weights) {
    if (image.width() != target.width() || image.height() != target.height())
        fail("", "target",
             "target is " + std::to_string(target.width()) + "x" + std::to_string(target.height()) +
                 " but the rendering is " + std::to_string(image.width()) + "x" + std::to_string(image.height()));
    if (!weights.empty() && (weights.width() != image.width() || weights.height() != image.height()))
        fail("", "weights", "weight image size differs from the rendering");
    LossResult result;
    result.gradient = Image(image.width(), image.height());
    const double norm = 1.0 / (3.0 * double(image.pixelCount()));
    double sum = 0.0;
    for (size_t i = 0; i < image.pixelCount(); ++i) {
        const double w = weights.empty() ? 1.0 : double(weights[i].x);
        for (int c = 0; c < 3; ++c) {
            const double d = double(image[i][c]) - double(target[i][c]);
            if (type == LossType::L2) {
                sum += w * d * d;
                result.gradient[i][c] = float(2.0 * w * d * norm);
            } else {
                sum += w * std::abs(d);
                result.gradient[i][c] = float(w * (d > 0.0 ? 1.0 : d < 0.0 ? -1.0 : 0.0) * norm);
            }
        }
    }
    result.value = sum * norm;
    return result;
}

}  // namespace psdr
