#include "core/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include "core/atomic_file.h"
#include "core/error.h"

namespace psdr {

Color Image::mean() const {
    glm::dvec3 sum(0.0);
    for (const Color& c : pixels_) sum += glm::dvec3(c);
    return pixels_.empty() ? Color(0.0f) : Color(sum / double(pixels_.size()));
}

float srgbToLinear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

Image readImage(const std::filesystem::path& path) {
    const std::string name = path.string();
    if (!std::filesystem::exists(path)) fail(name, "", "file not found");
    auto input = OIIO::ImageInput::open(name);
    if (!input) fail(name, "", "cannot read image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = input->spec();
    const int width = spec.width, height = spec.height, channels = spec.nchannels;
    if (width <= 0 || height <= 0 || channels <= 0) fail(name, "", "image has no pixels");
    const bool isFloat = spec.format.is_floating_point();
    std::vector<float> data(size_t(width) * height * channels);
    if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data()))
        fail(name, "", "cannot decode image (" + input->geterror() + ")");
    input->close();

    Image image(width, height);
    for (size_t i = 0; i < image.pixelCount(); ++i) {
        const float* p = &data[i * channels];
        Color c = channels >= 3 ? Color(p[0], p[1], p[2]) : Color(p[0]);
        if (!isFloat) c = Color(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
        if (!isFinite(c))
            fail(name, "pixel (" + std::to_string(i % width) + ", " + std::to_string(i / width) + ")",
                 "non-finite value");
        image[i] = c;
    }
    return image;
}

void writeImage(const Image& image, const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    const bool linear = ext == ".exr" || ext == ".hdr";
    if (!linear && ext != ".png" && ext != ".jpg" && ext != ".jpeg")
        fail(path.string(), "", "unsupported output format '" + ext + "' (use .exr or .png)");

    AtomicFile file(path);
    auto output = OIIO::ImageOutput::create(file.temporaryPath().string());
    if (!output) fail(path.string(), "", "cannot create image writer (" + OIIO::geterror() + ")");
    const int w = image.width(), h = image.height();
    bool ok;
    if (linear) {
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
        ok = output->open(file.temporaryPath().string(), spec) &&
             output->write_image(OIIO::TypeDesc::FLOAT, image.pixels().data());
    } else {
        std::vector<unsigned char> bytes(size_t(w) * h * 3);
        for (size_t i = 0; i < image.pixelCount(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = std::isfinite(image[i][c]) ? linearToSrgb(std::clamp(image[i][c], 0.0f, 1.0f)) : 0.0f;
                bytes[i * 3 + c] = (unsigned char)std::lround(v * 255.0f);
            }
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
        ok = output->open(file.temporaryPath().string(), spec) &&
             output->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    }
    ok = output->close() && ok;
    if (!ok) fail(path.string(), "", "cannot write image (" + output->geterror() + ")");
    file.commit();
}

}  // namespace psdr
