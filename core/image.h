// Linear float RGB images, and reading/writing them through OpenImageIO.
// EXR is linear float; PNG (and other 8-bit formats) are sRGB-encoded on disk.
#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <vector>
#include <psdr/core/math.h>

namespace psdr {

class Image {
public:
    Image() = default;
    Image(int width, int height, Color fill = Color(0.0f))
        : width_(width), height_(height), pixels_(size_t(width) * size_t(height), fill) {}

    int width() const { return width_; }
    int height() const { return height_; }
    size_t pixelCount() const { return pixels_.size(); }
    bool empty() const { return pixels_.empty(); }

    Color& operator()(int x, int y) { return pixels_[size_t(y) * size_t(width_) + size_t(x)]; }
    const Color& operator()(int x, int y) const { return pixels_[size_t(y) * size_t(width_) + size_t(x)]; }
    Color& operator[](size_t i) { return pixels_[i]; }
    const Color& operator[](size_t i) const { return pixels_[i]; }
    std::vector<Color>& pixels() { return pixels_; }
    const std::vector<Color>& pixels() const { return pixels_; }

    Color mean() const;

private:
    int width_ = 0, height_ = 0;
    std::vector<Color> pixels_;
};

float srgbToLinear(float v);
float linearToSrgb(float v);

// Reads any format OpenImageIO knows. 8/16-bit integer images are taken as sRGB and converted to
// linear; float images (EXR, HDR) are taken as linear. Alpha is dropped, grey is replicated.
// Throws psdr::Error naming the file on failure or on non-finite texels.
Image readImage(const std::filesystem::path& path);

// readImage for a PNG or JPEG file held in memory (an image embedded in a glTF file): the same
// conversions, except that colour next to alpha is taken as stored, not premultiplied. Errors name
// `name` and `field`; anything else than PNG or JPEG, and more than 16384 texels a side, is refused.
Image decodeImage(std::span<const unsigned char> encoded, const std::string& name, const std::string& field);

// Writes by extension: .exr (linear float RGB) or .png/.jpg (sRGB 8-bit, clamped). The file is
// written under a temporary name and renamed, so a failed write never leaves a partial file.
void writeImage(const Image& image, const std::filesystem::path& path);

}  // namespace psdr
