// Forward rendering cost against the cost of its rays alone: the renderer's rays per second next
// to raw Embree closest-hit + occlusion queries on exactly the same rays, as a ratio measured in
// one process; the cost of RIS per candidate (B.2) as M grows; 1 → 2 thread scaling.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cstring>
#include <psdr/core/io/scene_loader.h>
#include <psdr/core/light_sampler.h>
#include <psdr/core/parallel.h>
#include <psdr/core/resources.h>
#include <psdr/core/surface_point.h>
#include <psdr/geometry/ray_tracer.h>
#include <psdr/integrators/forward/forward_renderer.h>

namespace psdr {
namespace {

struct BenchScene {
    Scene scene;
    std::unique_ptr<RayTracer> tracer;
    std::unique_ptr<LightSampler> lights;
};

// 0: the Cornell box (36 triangles: rays are nearly free, so shading overhead shows most);
// 1: the glTF box scene; 2: the painting (texture lookups, spot lights).
const BenchScene& benchScene(int index) {
    static const char* files[] = {"cornell/cornell.json", "gltf_box/box.json", "painting/painting.json"};
    static BenchScene scenes[3];
    BenchScene& b = scenes[index];
    if (!b.tracer) {
        b.scene = loadScene(std::string(PSDR_SOURCE_DIR) + "/data/scenes/" + files[index]);
        b.tracer = std::make_unique<RayTracer>(b.scene);
        b.lights = std::make_unique<LightSampler>(b.scene);
    }
    return b;
}

// The rays a 1-spp PT render traces: one camera ray per pixel and a shadow ray where the light
// sample contributes, generated with the renderer's own random streams.
struct RaySet {
    std::vector<RTCRayHit> camera;
    std::vector<RTCRay> shadow;
};

RTCRay toRTC(const Ray& r) {
    RTCRay out{};
    out.org_x = r.origin.x, out.org_y = r.origin.y, out.org_z = r.origin.z;
    out.dir_x = r.direction.x, out.dir_y = r.direction.y, out.dir_z = r.direction.z;
    out.tnear = r.tnear, out.tfar = r.tfar, out.mask = 0xffffffffu;
    return out;
}

RaySet ptRays(const BenchScene& s) {
    RaySet rays;
    const Camera& camera = s.scene.cameras[0];
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            const uint64_t pixel = uint64_t(y) * camera.width() + x;
            Rng cameraRng(1, kPurposeCamera, 0, pixel, 0), lightRng(1, kPurposeLight, 0, pixel, 0);
            const Vec3 dir = camera.direction(x + cameraRng.next(), y + cameraRng.next());
            RTCRayHit rh{};
            rh.ray = toRTC(Ray{camera.eye(), dir});
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rays.camera.push_back(rh);
            const auto hit = s.tracer->intersect(Ray{camera.eye(), dir});
            if (!hit) continue;
            const SurfacePoint x1 = resolveSurfacePoint(s.scene, hit->triangle, hit->bary);
            const float u0 = lightRng.next(), u1 = lightRng.next(), u2 = lightRng.next();
            const LightContribution c =
                unshadowedContribution(x1, -dir, s.lights->resolve(s.lights->sample(u0, u1, u2)), *s.tracer, s.scene);
            if (c.value != Color(0.0f)) rays.shadow.push_back(toRTC(c.shadowRay));
        }
    return rays;
}

// A separate Embree scene over the same triangles: the raw cost with no wrapper at all.
struct RawEmbree {
    RTCDevice device;
    RTCScene scene;
    explicit RawEmbree(const Scene& s) {
        device = rtcNewDevice(nullptr);
        scene = rtcNewScene(device);
        for (size_t i = 0; i < s.shapes.size(); ++i) {
            const TriangleMesh& m = s.shapes[i].mesh;
            RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  sizeof(Vec3), m.positions.size() + 1));
            std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(Vec3));
            auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                     sizeof(glm::uvec3), m.triangles.size()));
            std::memcpy(t, m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3));
            rtcCommitGeometry(g);
            rtcAttachGeometry(scene, g);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(scene);
    }
    ~RawEmbree() {
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
    }
    void trace(RaySet& rays) const {  // Embree writes its results into the rays
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (RTCRayHit& rh : rays.camera) rtcIntersect1(scene, &context, &rh);
        for (RTCRay& r : rays.shadow) rtcOccluded1(scene, &context, &r);
        benchmark::DoNotOptimize(rays.camera.data());
    }
};

// Single-threaded so the comparison is per core: the renderer at 1 spp with PT, against raw Embree
// on the same camera and shadow rays.
void BM_RendererVersusRawEmbree(benchmark::State& state) {
    const BenchScene& s = benchScene(int(state.range(0)));
    const RaySet rays = ptRays(s);
    const RawEmbree raw(s.scene);
    const double rayCount = double(rays.camera.size() + rays.shadow.size());
    RenderOptions options;
    options.method = Method::PT;
    options.spp = 1;
    options.showProgress = false;
    const ForwardRenderer renderer(s.scene, *s.tracer, *s.lights);
    const ThreadLimit serial(1);
    double rawSeconds = 0.0, renderSeconds = 0.0;
    uint64_t renderRays = 0;
    for (auto _ : state) {
        RaySet fresh = rays;  // untouched copies, made outside the timed region
        Timer t;
        raw.trace(fresh);
        rawSeconds += t.seconds();
        t.reset();
        const RenderResult r = renderer.render(options);
        renderSeconds += t.seconds();
        renderRays += r.rays;
    }
    const double n = double(state.iterations());
    state.counters["raw_rays_per_s"] = rayCount * n / rawSeconds;
    state.counters["render_rays_per_s"] = double(renderRays) / renderSeconds;
    state.counters["render_over_raw_time_per_ray"] =
        (renderSeconds / double(renderRays)) / (rawSeconds / (rayCount * n));
}

// Time per candidate of streaming RIS with visibility in the target (Eq. 14): a camera ray, then
// M candidates each with a shadow ray. Reported per candidate, it should be flat in M.
void BM_RISPerCandidate(benchmark::State& state) {
    const BenchScene& s = benchScene(0);
    RenderOptions options;
    options.method = Method::RIS;
    options.spp = 1;
    options.ris.candidates = int(state.range(0));
    options.showProgress = false;
    const ForwardRenderer renderer(s.scene, *s.tracer, *s.lights);
    const Camera& camera = s.scene.cameras[0];
    const double pixels = double(camera.width()) * camera.height();
    for (auto _ : state) benchmark::DoNotOptimize(renderer.render(options).image.pixels().data());
    state.counters["ns_per_candidate"] =
        benchmark::Counter(pixels * double(options.ris.candidates) * 1e-9,
                           benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// 1 → 2 thread scaling of a forward render (the painting, RIS, 4 spp): compare the two rows.
void BM_RenderThreads(benchmark::State& state) {
    const BenchScene& s = benchScene(2);
    RenderOptions options;
    options.spp = 4;
    options.showProgress = false;
    const ForwardRenderer renderer(s.scene, *s.tracer, *s.lights);
    const ThreadLimit threads(int(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(renderer.render(options).image.pixels().data());
}

}  // namespace
}  // namespace psdr

BENCHMARK(psdr::BM_RenderThreads)->DenseRange(1, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(psdr::BM_RendererVersusRawEmbree)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(psdr::BM_RISPerCandidate)->RangeMultiplier(2)->Range(1, 32)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
