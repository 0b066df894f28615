// Reflectance textures: a constant RGB or a bilinearly filtered image with repeat wrapping.
// uv (0,0) is the top-left corner of the image; texel (i, j) has its centre at ((i+.5)/W, (j+.5)/H).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <psdr/core/image.h>

namespace psdr {

struct BilinearFootprint {
    int x0, y0, x1, y1;  // the four texels, already wrapped
    float fx, fy;        // weights of x1 and y1
};

BilinearFootprint bilinearFootprint(int width, int height, Vec2 uv);

// "pixel (x, y) is negative (-0.2)" for the first texel with a negative channel: a reflectance
// texture must not have one (it would give negative radiance).
std::optional<std::string> negativeTexel(const Image& image);

class Texture {
public:
    Texture() = default;
    explicit Texture(Color constant) : constant_(constant) {}
    explicit Texture(std::shared_ptr<Image> image) : image_(std::move(image)) {}

    bool isConstant() const { return !image_; }
    const Color& constant() const { return constant_; }
    const std::shared_ptr<Image>& image() const { return image_; }
    Color& constant() { return constant_; }
    std::shared_ptr<Image>& image() { return image_; }

    Color eval(Vec2 uv) const;

private:
    Color constant_{0.0f};
    std::shared_ptr<Image> image_;
};

}  // namespace psdr
