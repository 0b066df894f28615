#include <psdr/core/texture.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace psdr {

static int wrap(int i, int n) {
    const int r = i % n;
    return r < 0 ? r + n : r;
}

BilinearFootprint bilinearFootprint(int width, int height, Vec2 uv) {
    const float x = uv.x * float(width) - 0.5f;
    const float y = uv.y * float(height) - 0.5f;
    const float xf = std::floor(x), yf = std::floor(y);
    const int xi = int(xf), yi = int(yf);
    return {wrap(xi, width), wrap(yi, height), wrap(xi + 1, width), wrap(yi + 1, height), x - xf, y - yf};
}

std::optional<std::string> negativeTexel(const Image& image) {
    for (size_t i = 0; i < image.pixelCount(); ++i) {
        const Color& c = image[i];
        const float lowest = std::min({c.x, c.y, c.z});
        if (lowest < 0.0f) {
            char value[32];
            std::snprintf(value, sizeof(value), "%g", double(lowest));
            return "pixel (" + std::to_string(i % size_t(image.width())) + ", " +
                   std::to_string(i / size_t(image.width())) + ") is negative (" + value + ")";
        }
    }
    return std::nullopt;
}

Color Texture::eval(Vec2 uv) const {
    if (!image_) return constant_;
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return Color(0.0f);
    const Image& im = *image_;
    const BilinearFootprint f = bilinearFootprint(im.width(), im.height(), uv);
    const Color top = glm::mix(im(f.x0, f.y0), im(f.x1, f.y0), f.fx);
    const Color bottom = glm::mix(im(f.x0, f.y1), im(f.x1, f.y1), f.fx);
    return glm::mix(top, bottom, f.fy);
}

}  // namespace psdr
