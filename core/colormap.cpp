#include "core/colormap.h"

#include <algorithm>
#include <cmath>

namespace psdr {

float robustSignedScale(const Image& image) {
    std::vector<float> magnitudes;
    magnitudes.reserve(image.pixelCount());
    for (const Color& c : image.pixels())
        if (const float m = std::abs(average(c)); std::isfinite(m) && m > 0.0f) magnitudes.push_back(m);
    if (magnitudes.empty()) return 0.0f;
    const size_t k = std::min(magnitudes.size() - 1, size_t(0.99 * double(magnitudes.size())));
    std::nth_element(magnitudes.begin(), magnitudes.begin() + long(k), magnitudes.end());
    return magnitudes[k];
}

Image divergingColormap(const Image& image, float scale) {
    Image out(image.width(), image.height(), Color(1.0f));
    if (!(scale > 0.0f)) return out;
    const Color red(0.8f, 0.02f, 0.02f), blue(0.02f, 0.1f, 0.8f);
    for (size_t i = 0; i < image.pixelCount(); ++i) {
        const float v = average(image[i]) / scale;
        if (!std::isfinite(v)) continue;
        const float t = std::min(std::abs(v), 1.0f);
        out[i] = glm::mix(Color(1.0f), v > 0.0f ? red : blue, t);
    }
    return out;
}

}  // namespace psdr
