// Embree queries: hits come back as (global triangle id, barycentrics) that reproduce the hit
// point; occlusion respects the segment ends; moving vertices and refitting moves the hits.
#include <gtest/gtest.h>

#include <psdr/core/surface_point.h>
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

json twoQuads() {
    return {{"camera", {{"eye", {0, 0, 5}}, {"target", {0, 0, 0}}, {"fov_y_deg", 40}, {"width", 4}, {"height", 4}}},
            {"materials", {{"white", {{"type", "diffuse"}, {"albedo", 0.5}}}}},
            {"shapes",
             {{{"name", "back"}, {"type", "rectangle"}, {"size", {4, 4}}, {"material", "white"}},
              {{"name", "front"},
               {"type", "rectangle"},
               {"size", {1, 1}},
               {"material", "white"},
               {"emitter", {{"radiance", 1}}},
               {"transform", {{"translate", {0.5, 0.5, 1}}}}}}}};
}

TEST(RayTracer, HitsAreMaterialPoints) {
    TempDir dir;
    const auto s = loadJsonScene(dir, twoQuads());
    for (const Vec3 target : {Vec3(0.7f, 0.8f, 0.0f), Vec3(-1.2f, 0.3f, 0.0f)}) {
        const Vec3 eye(0, 0, 5);
        const auto hit = s->tracer->intersect(Ray{eye, target - eye});
        ASSERT_TRUE(hit);
        const SurfacePoint p = resolveSurfacePoint(s->scene, hit->triangle, hit->bary);
        const Vec3 expected = eye + hit->t * (target - eye);
        EXPECT_NEAR(glm::distance(p.position, expected), 0.0f, 1e-5f);
        // (0.7, 0.8) is behind the front quad [0,1]², (−1.2, 0.3) is not.
        const bool front = target.x > 0.0f;
        EXPECT_EQ(s->scene.locate(hit->triangle).shape, front ? 1u : 0u);
        EXPECT_NEAR(p.position.z, front ? 1.0f : 0.0f, 1e-5f);
    }
    EXPECT_FALSE(s->tracer->intersect(Ray{Vec3(0, 0, 5), Vec3(0, 0, 1)}));
}

TEST(RayTracer, SegmentsStopShortOfTheirEnds) {
    TempDir dir;
    const auto s = loadJsonScene(dir, twoQuads());
    // From the back quad to a point on the front quad: the front quad is the end, not an occluder.
    EXPECT_FALSE(s->tracer->occluded(s->tracer->segment(Vec3(0.5f, 0.5f, 0.0f), Vec3(0.5f, 0.5f, 1.0f))));
    // Through the front quad to a point beyond it: occluded.
    EXPECT_TRUE(s->tracer->occluded(s->tracer->segment(Vec3(0.5f, 0.5f, 0.0f), Vec3(0.5f, 0.5f, 2.0f))));
}

TEST(RayTracer, PacketQueriesMatchSingleRays) {
    TempDir dir;
    const auto s = loadJsonScene(dir, twoQuads());
    Ray rays[8];
    int valid[8];
    for (int i = 0; i < 8; ++i) {
        rays[i] = Ray{Vec3(0, 0, 5), Vec3(-1.5f + 0.4f * i, 0.6f, -5.0f)};
        valid[i] = i != 3;
    }
    std::optional<Hit> hits[8];
    bool blocked[8];
    s->tracer->intersect8(valid, rays, hits);
    s->tracer->occluded8(valid, rays, blocked);
    for (int i = 0; i < 8; ++i) {
        const auto single = s->tracer->intersect(rays[i]);
        if (!valid[i]) {
            EXPECT_FALSE(hits[i]);
            EXPECT_FALSE(blocked[i]);
            continue;
        }
        ASSERT_EQ(bool(hits[i]), bool(single)) << i;
        EXPECT_EQ(blocked[i], bool(single)) << i;
        if (single) {
            EXPECT_EQ(hits[i]->triangle, single->triangle);
            EXPECT_NEAR(hits[i]->t, single->t, 1e-6f);
        }
    }
}

TEST(RayTracer, RefitFollowsMovedVertices) {
    TempDir dir;
    auto s = loadJsonScene(dir, twoQuads());
    const Ray ray{Vec3(0.5f, 0.5f, 5.0f), Vec3(0, 0, -1)};
    ASSERT_NEAR(s->tracer->intersect(ray)->t, 4.0f, 1e-5f);
    // Move the front quad to z = 3 and sideways so that the ray now hits the back quad's other part.
    s->scene.shapes[1].mesh.transform.translate = Vec3(0.5f, 0.5f, 3.0f);
    s->scene.updateGeometry();
    s->tracer->updateGeometry();
    EXPECT_NEAR(s->tracer->intersect(ray)->t, 2.0f, 1e-5f);
    s->scene.shapes[1].mesh.transform.translate = Vec3(3.0f, 0.5f, 1.0f);
    s->scene.updateGeometry();
    s->tracer->updateGeometry();
    const auto hit = s->tracer->intersect(ray);
    EXPECT_EQ(s->scene.locate(hit->triangle).shape, 0u);
    EXPECT_NEAR(hit->t, 5.0f, 1e-5f);
}

TEST(Images, RealEnvironmentMapsLoad) {
    // museum.exr is half-float with PIZ compression; venice_sunset is Radiance RGBE.
    const Image museum = readImage(assetData("envmaps/museum.exr"));
    EXPECT_EQ(museum.width(), 512);
    EXPECT_EQ(museum.height(), 256);
    const Image venice = readImage(assetData("envmaps/venice_sunset_1k.hdr"));
    EXPECT_EQ(venice.width(), 1024);
    EXPECT_EQ(venice.height(), 512);
    EXPECT_GT(maxComponent(venice.mean()), 0.0f);
    // The sun makes the map very uneven: its brightest texel is far above the mean.
    float brightest = 0.0f;
    for (const Color& c : venice.pixels()) brightest = std::max(brightest, maxComponent(c));
    EXPECT_GT(brightest, 50.0f * maxComponent(venice.mean()));
}

}  // namespace
}  // namespace psdr::test
