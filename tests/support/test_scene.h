// Test helpers: scenes written as JSON into a fresh temporary directory and loaded through the
// real loader, and per-pixel sample statistics for unbiasedness tests.
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <nlohmann/json.hpp>

#include <psdr/core/io/scene_loader.h>
#include <psdr/core/light_sampler.h>
#include <psdr/geometry/ray_tracer.h>
#include <psdr/integrators/forward/forward_renderer.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>

namespace psdr::test {

// A temporary directory removed when the object dies.
class TempDir {
public:
    TempDir();
    ~TempDir();
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path write(const std::string& name, const std::string& text) const;

private:
    std::filesystem::path path_;
};

// Everything needed to render a loaded scene.
struct LoadedScene {
    Scene scene;
    std::unique_ptr<RayTracer> tracer;
    std::unique_ptr<LightSampler> lights;
    ForwardRenderer renderer() const { return ForwardRenderer(scene, *tracer, *lights); }
};

std::unique_ptr<LoadedScene> loadJsonScene(const TempDir& dir, const nlohmann::json& scene);
std::unique_ptr<LoadedScene> loadSceneFile(const std::filesystem::path& path);

// Mean and standard error of a pixel's camera-sample estimates (n independent samples).
struct PixelStatistics {
    double mean[3] = {0, 0, 0};
    double standardError[3] = {0, 0, 0};
};

PixelStatistics pixelStatistics(const LoadedScene& s, const RenderOptions& options, int x, int y, int samples);

// The same for the interior derivative dI/dθ_k at a pixel (per-sample estimates of the path's
// derivative, keyed like the renderer's passes).
PixelStatistics derivativeStatistics(const DifferentiableScene& s, const GradientOptions& options, ad::ParamIndex k,
                                     int x, int y, int samples);

// Per-pixel mean and standard error over independent runs (seeds seed0, seed0+1, ...) of an image
// function, e.g. the frame mean of a ReSTIR sequence (frames within a run are correlated, runs are
// not, so the spread across runs is an honest error).
std::vector<PixelStatistics> statisticsOverRuns(int runs, uint64_t seed0,
                                                const std::function<Image(uint64_t seed)>& run);

// Mean and standard error over `runs` independent runs of a scalar estimate (seeds 100, 101, ...).
struct Estimate {
    double mean = 0.0, standardError = 0.0;
};
Estimate overSeeds(int runs, const std::function<double(uint64_t seed)>& sample);

// A DifferentiableScene from a JSON scene written into dir.
std::unique_ptr<DifferentiableScene> differentiableScene(const TempDir& dir, const nlohmann::json& scene,
                                                         const std::vector<std::string>& parameters);

// Paths of the third-party test assets in data/assets (data/SOURCES.md) and of the project's own data/.
std::filesystem::path assetData(const std::string& relative);
std::filesystem::path projectData(const std::string& relative);

}  // namespace psdr::test
