#include "bench/candidate_census.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include <psdr/core/rng.h>
#include <psdr/core/surface_point.h>
#include <psdr/integrators/forward/direct_lighting.h>

namespace psdr::bench {
namespace {

constexpr int kCensusCandidates = 32;  // per pixel

void countAt(const SurfacePoint& x1, const Vec3& wo, const DifferentiableScene& scene, int perPixel, Rng& rng,
             CandidateCensus& census) {
    const LightSampler& lights = scene.lights();
    for (int m = 0; m < perPixel; ++m) {
        const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
        const LightSample y = lights.sample(u0, u1, u2);
        ++census.drawn;
        if (!(lights.pdf(y) > 0.0f)) continue;
        const LightContribution c = unshadowedContribution(x1, wo, lights.resolve(y), scene.tracer(), scene.scene());
        if (c.value == Color(0.0f)) continue;
        ++census.contributing;
        if (!scene.tracer().occluded(c.shadowRay)) ++census.visible;
    }
}

}  // namespace

CandidateCensus countCandidates(const DifferentiableScene& scene, int perPixel, uint64_t seed) {
    const Camera& camera = scene.scene().cameras[0];
    CandidateCensus census;
    for (int py = 0; py < camera.height(); ++py)
        for (int px = 0; px < camera.width(); ++px) {
            const Vec3 direction = camera.direction(float(px) + 0.5f, float(py) + 0.5f);
            const std::optional<Hit> hit = scene.tracer().intersect(Ray{camera.eye(), direction});
            if (!hit) continue;
            const SurfacePoint x1 = resolveSurfacePoint(scene.scene(), hit->triangle, hit->bary);
            if (!x1.material) continue;
            Rng rng(seed, 0, 0, uint64_t(py) * uint64_t(camera.width()) + uint64_t(px), 0);
            countAt(x1, -direction, scene, perPixel, rng, census);
        }
    return census;
}

namespace {

// One table row and one record: the census of one scene file.
void reportScene(const std::string& name, Lighting lighting, const std::filesystem::path& file, int resolution,
                 Report& report, std::string& table) {
    const auto scene = loadBenchScene(file, resolution, {});
    const CandidateCensus census = countCandidates(*scene, kCensusCandidates, 1);
    report.record({{"kind", "candidate_census"},
                   {"scene", name},
                   {"lighting", lightingName(lighting)},
                   {"resolution", resolution},
                   {"candidates", census.drawn},
                   {"contributing_fraction", census.contributingFraction()},
                   {"visible_fraction", census.visibleFraction()}});
    char row[192];
    std::snprintf(row, sizeof row, "| %s | %s | %llu | %.3f | %.3f |\n", name.c_str(), lightingName(lighting),
                  (unsigned long long)census.drawn, census.contributingFraction(), census.visibleFraction());
    table += row;
}

}  // namespace

void reportCandidateCensus(const std::filesystem::path& paperScenes, int resolution, Report& report) {
    std::vector<std::filesystem::path> folders;
    if (std::filesystem::is_directory(paperScenes))
        for (const auto& entry : std::filesystem::directory_iterator(paperScenes))
            if (std::filesystem::exists(entry.path() / "bench.json")) folders.push_back(entry.path());
    std::sort(folders.begin(), folders.end());
    std::string table =
        "## Light candidates\n\nThe fraction of RIS candidates (drawn from p_c, " + std::to_string(kCensusCandidates) +
        " per pixel centre, " + std::to_string(resolution) +
        "² pixels, first camera) that land on a light with a non-zero unshadowed contribution, and "
        "on one that is also visible, in each lighting regime a scene has (docs/bench-scenes.md).\n\n"
        "| scene | lighting | candidates | contributing | visible and contributing |\n|---|---|---|---|---|\n";
    for (const std::filesystem::path& folder : folders) {
        const nlohmann::json bench = readJson(folder / "bench.json");
        for (Lighting lighting : kLightings)
            if (bench.contains(sceneField(lighting)))
                reportScene(folder.filename().string(), lighting,
                            folder / bench.at(sceneField(lighting)).get<std::string>(), resolution, report, table);
    }
    report.markdown += table + "\n";
}

}  // namespace psdr::bench
