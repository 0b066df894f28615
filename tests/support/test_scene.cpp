#include "test_scene.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>

namespace psdr::test {

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("psdr-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

std::filesystem::path TempDir::write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

std::filesystem::path sharedData(const std::string& relative) {
    return std::filesystem::path(PSDR_SHARED_DATA_DIR) / relative;
}

std::filesystem::path projectData(const std::string& relative) {
    return std::filesystem::path(PSDR_SOURCE_DIR) / "data" / relative;
}

std::unique_ptr<LoadedScene> loadSceneFile(const std::filesystem::path& path) {
    auto s = std::make_unique<LoadedScene>();
    s->scene = loadScene(path);
    s->tracer = std::make_unique<RayTracer>(s->scene);
    s->lights = std::make_unique<LightSampler>(s->scene);
    return s;
}

std::unique_ptr<LoadedScene> loadJsonScene(const TempDir& dir, const nlohmann::json& scene) {
    return loadSceneFile(dir.write("scene.json", scene.dump(2)));
}

PixelStatistics pixelStatistics(const LoadedScene& s, const RenderOptions& options, int x, int y, int samples) {
    const ForwardRenderer renderer = s.renderer();
    const Camera& camera = s.scene.cameras[size_t(options.camera)];
    const uint64_t pixel = uint64_t(y) * uint64_t(camera.width()) + uint64_t(x);
    double sum[3] = {0, 0, 0}, sumSq[3] = {0, 0, 0};
    RayCount count;
    for (int i = 0; i < samples; ++i) {
        Sampler cameraRng(options.seed, kPurposeCamera, options.frame, pixel, uint64_t(i));
        Sampler lightRng(options.seed, kPurposeLight, options.frame, pixel, uint64_t(i));
        const float sx = float(x) + cameraRng.next(), sy = float(y) + cameraRng.next();
        const Color L = renderer.radiance(camera, sx, sy, options, lightRng, count);
        for (int c = 0; c < 3; ++c) {
            sum[c] += L[c];
            sumSq[c] += double(L[c]) * L[c];
        }
    }
    PixelStatistics stats;
    for (int c = 0; c < 3; ++c) {
        stats.mean[c] = sum[c] / samples;
        const double variance = std::max(0.0, (sumSq[c] / samples - stats.mean[c] * stats.mean[c]) * samples / (samples - 1));
        stats.standardError[c] = std::sqrt(variance / samples);
    }
    return stats;
}

}  // namespace psdr::test
