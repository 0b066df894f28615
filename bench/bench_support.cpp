#include "bench/bench_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <psdr/core/atomic_file.h>
#include <psdr/core/error.h>
#include <psdr/core/io/scene_loader.h>

namespace psdr::bench {

namespace {

double squaredDistance(const Image& a, const Image& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c) sum += (double(a[i][c]) - double(b[i][c])) * (double(a[i][c]) - double(b[i][c]));
    return sum;
}

}  // namespace

nlohmann::json readJson(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) fail(file.string(), "", "cannot read");
    return nlohmann::json::parse(in);
}

double relativeError(const Image& a, const Image& reference) {
    const double norm = squaredDistance(reference, Image(reference.width(), reference.height()));
    return norm > 0.0 ? std::sqrt(squaredDistance(a, reference) / norm) : 0.0;
}

double relativeMse(const Image& a, const Image& reference, double epsilon) {
    double sum = 0.0;
    for (size_t i = 0; i < a.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double r = reference[i][c], d = double(a[i][c]) - r;
            sum += d * d / (r * r + epsilon);
        }
    return sum / (3.0 * double(a.pixelCount()));
}

double relativeMseEpsilon(const Image& reference) {
    double sum = 0.0;
    for (size_t i = 0; i < reference.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c) sum += std::abs(double(reference[i][c]));
    const double scale = 0.1 * sum / (3.0 * double(reference.pixelCount()));
    return scale * scale;
}

ImageErrors imageErrors(const Image& a, const Reference& reference) {
    return {relativeError(a, reference.image), relativeMse(a, reference.image, reference.mseEpsilon())};
}

const char* sceneField(Lighting lighting) { return lighting == Lighting::Paper ? "paper_lighting" : "scene"; }

const char* lightingName(Lighting lighting) { return lighting == Lighting::Paper ? "paper" : "easy"; }

std::unique_ptr<DifferentiableScene> loadBenchScene(const std::filesystem::path& file, int resolution,
                                                    const std::vector<std::string>& blocks) {
    Scene scene = loadScene(file.string());
    scene.cameras[0] = scene.cameras[0].withFilmSize(resolution, resolution);
    return std::make_unique<DifferentiableScene>(std::move(scene), blocks);
}

Reference cachedReference(const std::filesystem::path& file, const std::function<Image(uint64_t seed)>& half) {
    const std::filesystem::path errorFile = file.string() + ".json";
    if (std::filesystem::exists(file) && std::filesystem::exists(errorFile)) {
        const nlohmann::json errors = readJson(errorFile);
        if (errors.contains("relative_mse"))
            return {readImage(file), errors.at("relative_error").get<double>(),
                    errors.at("relative_mse").get<double>()};
    }
    std::fprintf(stderr, "psdr-bench: building reference %s\n", file.filename().c_str());
    const Image a = half(1000001), b = half(1000002);
    Image mean(a.width(), a.height());
    for (size_t i = 0; i < a.pixelCount(); ++i) mean[i] = 0.5f * (a[i] + b[i]);
    Reference reference{mean};
    const ImageErrors errors = imageErrors(a, reference);
    reference.relativeError = errors.relL2;
    reference.relativeMse = errors.relMse;
    writeImage(mean, file);
    writeTextFile(errorFile,
                  nlohmann::json{{"relative_error", errors.relL2}, {"relative_mse", errors.relMse}}.dump() + "\n");
    return reference;
}

int unitsFitting(double budget, double secondsPerUnit) {
    return std::max(1, int(std::lround(budget / secondsPerUnit)));
}

bool selected(const std::vector<std::string>& only, const std::string& suite) {
    return only.empty() || std::find(only.begin(), only.end(), suite) != only.end();
}

}  // namespace psdr::bench
