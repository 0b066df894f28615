#include "test_scene.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>

#include <psdr/integrators/interior/interior_estimator.h>
#include <psdr/integrators/pipeline/tape_sink.h>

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

std::filesystem::path assetData(const std::string& relative) {
    return std::filesystem::path(PSDR_SOURCE_DIR) / "data/assets" / relative;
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

namespace {

// Mean and standard error from per-sample values.
struct Moments {
    double sum[3] = {0, 0, 0}, sumSq[3] = {0, 0, 0};
    int n = 0;
    void add(const Color& v) {
        for (int c = 0; c < 3; ++c) {
            sum[c] += v[c];
            sumSq[c] += double(v[c]) * v[c];
        }
        ++n;
    }
    PixelStatistics statistics() const {
        PixelStatistics stats;
        for (int c = 0; c < 3; ++c) {
            stats.mean[c] = sum[c] / n;
            const double variance = std::max(0.0, (sumSq[c] / n - stats.mean[c] * stats.mean[c]) * n / (n - 1));
            stats.standardError[c] = std::sqrt(variance / n);
        }
        return stats;
    }
};

}  // namespace

PixelStatistics derivativeStatistics(const DifferentiableScene& s, const GradientOptions& options, ad::ParamIndex k,
                                     int x, int y, int samples) {
    const Camera& camera = s.scene().cameras[size_t(options.camera)];
    const uint64_t pixel = pixelKey(options.camera, uint64_t(y) * uint64_t(camera.width()) + uint64_t(x));
    const PathSampler sampler{s.scene(), s.tracer(), s.lights()};
    const ContributionContext ctx{s.scene(), s.geometry(), s.parameters(), camera};
    const InteriorEstimator interior(ctx);
    PassStatistics count;
    Moments moments;
    for (int i = 0; i < samples; ++i) {
        Rng cameraRng(options.seed, kPurposeCamera, options.frame, pixel, uint64_t(i));
        Rng lightRng(options.seed, kPurposeLight, options.frame, pixel, uint64_t(i));
        const Vec2 film(float(x) + cameraRng.next(), float(y) + cameraRng.next());
        const PathSample path = sampler.sample(camera, film, options.method, options.ris, lightRng, count);
        moments.add(interior.contributes(path) ? sweepDerivative(interior, path, k) : Color(0.0f));
    }
    return moments.statistics();
}

std::vector<PixelStatistics> statisticsOverRuns(int runs, uint64_t seed0,
                                                const std::function<Image(uint64_t seed)>& run) {
    std::vector<Moments> moments;
    for (int r = 0; r < runs; ++r) {
        const Image image = run(seed0 + uint64_t(r));
        if (moments.empty()) moments.resize(image.pixelCount());
        for (size_t i = 0; i < image.pixelCount(); ++i) moments[i].add(image[i]);
    }
    std::vector<PixelStatistics> stats;
    for (const Moments& m : moments) stats.push_back(m.statistics());
    return stats;
}

std::unique_ptr<DifferentiableScene> differentiableScene(const TempDir& dir, const nlohmann::json& scene,
                                                         const std::vector<std::string>& parameters) {
    return std::make_unique<DifferentiableScene>(loadScene(dir.write("scene.json", scene.dump(2))), parameters);
}

PixelStatistics pixelStatistics(const LoadedScene& s, const RenderOptions& options, int x, int y, int samples) {
    const ForwardRenderer renderer = s.renderer();
    const Camera& camera = s.scene.cameras[size_t(options.camera)];
    const uint64_t pixel = pixelKey(options.camera, uint64_t(y) * uint64_t(camera.width()) + uint64_t(x));
    PassStatistics count;
    Moments moments;
    for (int i = 0; i < samples; ++i) {
        Rng cameraRng(options.seed, kPurposeCamera, options.frame, pixel, uint64_t(i));
        Rng lightRng(options.seed, kPurposeLight, options.frame, pixel, uint64_t(i));
        const float sx = float(x) + cameraRng.next(), sy = float(y) + cameraRng.next();
        moments.add(renderer.radiance(camera, sx, sy, options, lightRng, count));
    }
    return moments.statistics();
}

Estimate overSeeds(int runs, const std::function<double(uint64_t seed)>& sample) {
    double sum = 0.0, squares = 0.0;
    for (int r = 0; r < runs; ++r) {
        const double v = sample(uint64_t(100 + r));
        sum += v;
        squares += v * v;
    }
    const double mean = sum / runs;
    return {mean, std::sqrt(std::max(0.0, squares / runs - mean * mean) / (runs - 1))};
}

}  // namespace psdr::test
