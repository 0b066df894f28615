#include <psdr/geometry/ray_tracer.h>

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <psdr/core/error.h>

namespace psdr {

struct RayTracer::Impl {
    const Scene* scene = nullptr;
    RTCDevice device = nullptr;
    RTCScene rtcScene = nullptr;
    std::vector<RTCGeometry> geometries;

    ~Impl() {
        if (rtcScene) rtcReleaseScene(rtcScene);
        if (device) rtcReleaseDevice(device);
    }

    void uploadPositions(size_t shape) {
        const auto& positions = scene->shapes[shape].mesh.positions;
        // Embree reads vertex buffers with 16-byte loads: the buffer has one float of padding.
        float* vertices = static_cast<float*>(rtcGetGeometryBufferData(geometries[shape], RTC_BUFFER_TYPE_VERTEX, 0));
        std::memcpy(vertices, positions.data(), positions.size() * sizeof(Vec3));
        rtcUpdateGeometryBuffer(geometries[shape], RTC_BUFFER_TYPE_VERTEX, 0);
    }
};

static void embreeError(void*, RTCError code, const char* message) {
    fail("", "embree", std::string(message ? message : "error ") + " (code " + std::to_string(int(code)) + ")");
}

RayTracer::RayTracer(const Scene& scene) : impl_(std::make_unique<Impl>()) {
    impl_->scene = &scene;
    impl_->device = rtcNewDevice("threads=0");  // use the caller's threads (oneTBB)
    if (!impl_->device) fail("", "embree", "cannot create device");
    rtcSetDeviceErrorFunction(impl_->device, embreeError, nullptr);
    impl_->rtcScene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->rtcScene, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->rtcScene, RTC_BUILD_QUALITY_MEDIUM);

    for (size_t s = 0; s < scene.shapes.size(); ++s) {
        const TriangleMesh& mesh = scene.shapes[s].mesh;
        RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_REFIT);
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, sizeof(Vec3),
                                mesh.positions.size() + 1);
        auto* indices = static_cast<glm::uvec3*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, sizeof(glm::uvec3), mesh.triangles.size()));
        std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
        impl_->geometries.push_back(geometry);
        impl_->uploadPositions(s);
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(impl_->rtcScene, geometry, unsigned(s));
        rtcReleaseGeometry(geometry);  // the scene holds the reference
    }
    rtcCommitScene(impl_->rtcScene);
    epsilon_ = epsilonFor(scene);
}

RayTracer::~RayTracer() = default;

void RayTracer::updateGeometry() {
    for (size_t s = 0; s < impl_->geometries.size(); ++s) {
        impl_->uploadPositions(s);
        rtcCommitGeometry(impl_->geometries[s]);
    }
    rtcCommitScene(impl_->rtcScene);
}

static RTCRay toRTC(const Ray& ray) {
    RTCRay r;
    r.org_x = ray.origin.x, r.org_y = ray.origin.y, r.org_z = ray.origin.z;
    r.dir_x = ray.direction.x, r.dir_y = ray.direction.y, r.dir_z = ray.direction.z;
    r.tnear = ray.tnear, r.tfar = ray.tfar;
    r.time = 0.0f, r.mask = 0xffffffffu, r.id = 0, r.flags = 0;
    return r;
}

std::optional<Hit> RayTracer::intersect(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray = toRTC(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->rtcScene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return Hit{impl_->scene->globalTriangle(rh.hit.geomID, rh.hit.primID), Vec2(rh.hit.u, rh.hit.v), rh.ray.tfar};
}

bool RayTracer::occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r = toRTC(ray);
    rtcOccluded1(impl_->rtcScene, &context, &r);
    return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void RayTracer::intersect8(const int valid[8], const Ray rays[8], std::optional<Hit> hits[8]) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) RTCRayHit8 rh;
    alignas(32) int mask[8];
    for (int i = 0; i < 8; ++i) {
        mask[i] = valid[i] ? -1 : 0;
        const Ray& ray = rays[i];
        rh.ray.org_x[i] = ray.origin.x, rh.ray.org_y[i] = ray.origin.y, rh.ray.org_z[i] = ray.origin.z;
        rh.ray.dir_x[i] = ray.direction.x, rh.ray.dir_y[i] = ray.direction.y, rh.ray.dir_z[i] = ray.direction.z;
        rh.ray.tnear[i] = ray.tnear, rh.ray.tfar[i] = ray.tfar;
        rh.ray.time[i] = 0.0f, rh.ray.mask[i] = 0xffffffffu, rh.ray.id[i] = unsigned(i), rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(mask, impl_->rtcScene, &context, &rh);
    for (int i = 0; i < 8; ++i) {
        if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
            hits[i].reset();
            continue;
        }
        hits[i] = Hit{impl_->scene->globalTriangle(rh.hit.geomID[i], rh.hit.primID[i]), Vec2(rh.hit.u[i], rh.hit.v[i]),
                      rh.ray.tfar[i]};
    }
}

void RayTracer::occluded8(const int valid[8], const Ray rays[8], bool occluded[8]) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    alignas(32) RTCRay8 r;
    alignas(32) int mask[8];
    for (int i = 0; i < 8; ++i) {
        mask[i] = valid[i] ? -1 : 0;
        const Ray& ray = rays[i];
        r.org_x[i] = ray.origin.x, r.org_y[i] = ray.origin.y, r.org_z[i] = ray.origin.z;
        r.dir_x[i] = ray.direction.x, r.dir_y[i] = ray.direction.y, r.dir_z[i] = ray.direction.z;
        r.tnear[i] = ray.tnear, r.tfar[i] = ray.tfar;
        r.time[i] = 0.0f, r.mask[i] = 0xffffffffu, r.id[i] = unsigned(i), r.flags[i] = 0;
    }
    rtcOccluded8(mask, impl_->rtcScene, &context, &r);
    for (int i = 0; i < 8; ++i) occluded[i] = valid[i] && r.tfar[i] < 0.0f;
}

Ray RayTracer::segment(const Vec3& from, const Vec3& to) const {
    const Vec3 d = to - from;
    const float length = glm::length(d);
    const float shorten = length > 0.0f ? epsilon_ / length : 0.0f;
    return Ray{from, d, shorten, 1.0f - shorten};
}

std::vector<std::string> precisionWarnings(const Scene& scene) {
    auto text = [](double v) {
        char out[32];
        std::snprintf(out, sizeof(out), "%.3g", v);
        return std::string(out);
    };
    const double offset = RayTracer::epsilonFor(scene), radius = scene.bounds().radius();
    const std::string offsetText =
        "the ray offset " + text(offset) + " (1e-5 of the scene radius " + text(radius) + ")";
    std::vector<std::string> warnings;
    float farthest = 0.0f;
    auto reach = [&](const Vec3& p) { farthest = std::max({farthest, std::abs(p.x), std::abs(p.y), std::abs(p.z)}); };
    reach(scene.bounds().lower), reach(scene.bounds().upper);
    for (const Camera& camera : scene.cameras) reach(camera.eye());
    const double spacing = double(farthest) * std::numeric_limits<float>::epsilon();
    if (spacing > offset)
        warnings.push_back("coordinates reach " + text(farthest) + ", where floats are " + text(spacing) +
                           " apart, coarser than " + offsetText +
                           ": rays hit the surfaces they leave and the image comes out too dark; move the "
                           "scene near the origin");
    double smallest = std::numeric_limits<double>::max();
    for (const AreaEmitter& emitter : scene.emitters) {
        Bounds box;
        for (const Vec3& p : scene.shapes[size_t(emitter.mesh)].mesh.positions) box.extend(p);
        smallest = std::min(smallest, double(glm::length(box.upper - box.lower)));
    }
    if (!scene.emitters.empty() && offset > 0.1 * smallest)
        warnings.push_back(offsetText + " exceeds a tenth of the smallest emitter (" + text(smallest) +
                           " across): rays skip what lies that close to where they start and the image comes out dark "
                           "or black; keep the shapes within a narrower range of sizes and positions");
    return warnings;
}

}  // namespace psdr
