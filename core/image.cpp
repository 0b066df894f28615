#include <psdr/core/image.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <psdr/core/atomic_file.h>
#include <psdr/core/error.h>
#include <psdr/core/input_file.h>

namespace psdr {

Color Image::mean() const {
    glm::dvec3 sum(0.0);
    for (const Color& c : pixels_) sum += glm::dvec3(c);
    return pixels_.empty() ? Color(0.0f) : Color(sum / double(pixels_.size()));
}

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

float linearToSrgb(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

namespace {

// OpenImageIO's messages can span lines; the error contract wants one.
std::string oneLine(std::string message) {
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    return message;
}

// The pixels of an opened image, converted as readImage documents; errors name `name` and `field`.
Image readPixels(OIIO::ImageInput& input, const std::string& name, const std::string& field) {
    const OIIO::ImageSpec& spec = input.spec();
    const int width = spec.width, height = spec.height, channels = spec.nchannels;
    if (width <= 0 || height <= 0 || channels <= 0) fail(name, field, "image has no pixels");
    const bool isFloat = spec.format.is_floating_point();
    std::vector<float> data(size_t(width) * height * channels);
    if (!input.read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data()))
        fail(name, field, "cannot decode image (" + oneLine(input.geterror()) + ")");
    input.close();

    Image image(width, height);
    for (size_t i = 0; i < image.pixelCount(); ++i) {
        const float* p = &data[i * channels];
        Color c = channels >= 3 ? Color(p[0], p[1], p[2]) : Color(p[0]);
        if (!isFloat) c = Color(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
        if (!isFinite(c))
            fail(name,
                 (field.empty() ? "" : field + " ") + "pixel (" + std::to_string(i % width) + ", " +
                     std::to_string(i / width) + ")",
                 "non-finite value");
        image[i] = c;
    }
    return image;
}

// Runs `read` with the process's stderr going to a temporary file, and returns what was written
// there: libpng prints "libpng error: …" itself before OpenImageIO hands the same error to us
// (OpenImageIO's handler returns, so libpng's default one runs too), and an error must be one line
// of ours. Images are read while the scene loads, when no other thread writes to stderr.
template <class Read>
std::string withStderrCaptured(const Read& read) {
    static std::mutex mutex;
    const std::lock_guard lock(mutex);
    std::FILE* capture = std::tmpfile();
    const int saved = capture ? ::dup(STDERR_FILENO) : -1;
    if (saved < 0) {
        if (capture) std::fclose(capture);
        read();
        return "";
    }
    std::fflush(stderr);
    ::dup2(::fileno(capture), STDERR_FILENO);
    std::exception_ptr thrown;
    try {
        read();
    } catch (...) {
        thrown = std::current_exception();
    }
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
    std::string text;
    std::rewind(capture);
    char buffer[512];
    for (size_t n; text.size() < 4096 && (n = std::fread(buffer, 1, sizeof(buffer), capture)) > 0;)
        text.append(buffer, n);
    std::fclose(capture);
    if (thrown) std::rethrow_exception(thrown);
    return oneLine(text);
}

bool startsWith(std::span<const unsigned char> bytes, std::initializer_list<unsigned char> magic) {
    return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
}

bool isPng(std::span<const unsigned char> bytes) {
    return startsWith(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'});
}

// Whether every chunk of a PNG, up to IEND, lies inside `png`. Then libpng never reads past the
// end: OpenImageIO 2.4's PNG read callback leaks its error message when it does (it longjmps
// past the std::string), which LeakSanitizer reports.
bool pngChunksFit(std::span<const unsigned char> png) {
    size_t at = 8;                   // after the signature
    while (png.size() - at >= 12) {  // length, type, CRC
        const size_t length =
            size_t(png[at]) << 24 | size_t(png[at + 1]) << 16 | size_t(png[at + 2]) << 8 | png[at + 3];
        if (length > png.size() - at - 12) return false;
        if (std::equal(png.begin() + at + 4, png.begin() + at + 8, "IEND")) return true;
        at += 12 + length;
    }
    return false;
}

}  // namespace

Image readImage(const std::filesystem::path& path) {
    const std::string name = path.string();
    checkInputFile(path);  // OpenImageIO opens it by name
    // A PNG cut short is refused before libpng reads past its end (pngChunksFit).
    std::ifstream file(path, std::ios::binary);
    unsigned char signature[8] = {};
    file.read(reinterpret_cast<char*>(signature), sizeof signature);
    if (isPng(std::span(signature, size_t(file.gcount())))) {
        const std::string bytes = readInputFile(path);
        if (!pngChunksFit(std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size())))
            fail(name, "", "cannot read image (PNG chunks run past the end of the file)");
    }
    std::optional<Image> image;
    std::string error;
    const std::string printed = withStderrCaptured([&] {
        auto input = OIIO::ImageInput::open(name);
        if (input) image = readPixels(*input, name, "");
        else
            error = oneLine(OIIO::geterror());
    });
    if (!image) fail(name, "", "cannot read image (" + (error.empty() ? printed : error) + ")");
    return std::move(*image);
}

Image decodeImage(std::span<const unsigned char> encoded, const std::string& name, const std::string& field) {
    // The format comes from the magic bytes, so OpenImageIO never guesses (nor looks for a file).
    const char* format = isPng(encoded) ? "png" : startsWith(encoded, {0xff, 0xd8, 0xff}) ? "jpeg" : nullptr;
    if (!format) fail(name, field, "image is neither PNG nor JPEG");
    if (format == std::string("png") && !pngChunksFit(encoded))
        fail(name, field, "PNG chunks run past the end of the image data");
    OIIO::Filesystem::IOMemReader memory(encoded.data(), encoded.size());  // outlives the reader, which closes it
    auto input = OIIO::ImageInput::create(format);
    if (!input || !input->supports("ioproxy"))
        fail(name, field,
             std::string("OpenImageIO cannot read ") + format + " from memory (" + oneLine(OIIO::geterror()) + ")");
    OIIO::ImageSpec config, spec;
    config.attribute("oiio:UnassociatedAlpha", 1);  // glTF colour is not premultiplied
    bool opened = false;
    const std::string printed = withStderrCaptured(
        [&] { opened = input->set_ioproxy(&memory) && input->open(std::string("embedded.") + format, spec, config); });
    if (!opened) {
        const std::string error = oneLine(input->geterror());
        fail(name, field, std::string("cannot read ") + format + " image (" + (error.empty() ? printed : error) + ")");
    }
    constexpr int kMaxSide = 16384;
    if (spec.width > kMaxSide || spec.height > kMaxSide)
        fail(name, field,
             "image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", more than " +
                 std::to_string(kMaxSide) + " texels a side");
    std::optional<Image> image;
    withStderrCaptured([&] { image = readPixels(*input, name, field); });
    return std::move(*image);
}

void writeImage(const Image& image, const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    const bool linear = ext == ".exr" || ext == ".hdr";
    if (!linear && ext != ".png" && ext != ".jpg" && ext != ".jpeg")
        fail(path.string(), "", "unsupported output format '" + ext + "' (use .exr or .png)");

    // Encoded in memory, then written by writeTextFile: OpenImageIO's PNG writer does not report
    // a failed write, so a full disk would leave a truncated file behind a success.
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    auto output = OIIO::ImageOutput::create(path.string());
    if (!output) fail(path.string(), "", "cannot create image writer (" + OIIO::geterror() + ")");
    const int w = image.width(), h = image.height();
    bool ok = output->set_ioproxy(&memory);
    if (linear) {
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
        ok = ok && output->open(path.string(), spec) &&
             output->write_image(OIIO::TypeDesc::FLOAT, image.pixels().data());
    } else {
        std::vector<unsigned char> bytes(size_t(w) * h * 3);
        for (size_t i = 0; i < image.pixelCount(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = std::isfinite(image[i][c]) ? linearToSrgb(std::clamp(image[i][c], 0.0f, 1.0f)) : 0.0f;
                bytes[i * 3 + c] = (unsigned char)std::lround(v * 255.0f);
            }
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
        ok = ok && output->open(path.string(), spec) && output->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    }
    ok = output->close() && ok;
    if (!ok) fail(path.string(), "", "cannot write image (" + oneLine(output->geterror()) + ")");
    writeTextFile(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace psdr
