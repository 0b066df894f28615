// ReservoirHistory: what a pass writes stays out of the history until keep() and update(); a view
// outside the mini-batch forwards its reservoirs unchanged (Algorithm 8); a pass of the wrong
// size is refused; a single view's history gives the frames a hand-kept store gives.
#include <gtest/gtest.h>

#include <algorithm>

#include <psdr/core/error.h>
#include <psdr/integrators/pipeline/reservoir_history.h>
#include "tests/support/scenes.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

GradientOptions restir(int camera, uint64_t frame, int spp = 2) {
    GradientOptions o;
    o.method = Method::ReSTIR;
    o.spp = spp;
    o.camera = camera;
    o.frame = frame;
    o.ris.candidates = 2;
    o.showProgress = false;
    return o;
}

// Two views of the lit floor.
json twoViews() {
    json scene = floorUnderLight();
    const json camera = scene["camera"];
    json other = camera;
    other["eye"] = {0.1, -0.2, 0.7};
    scene.erase("camera");
    scene["cameras"] = {camera, other};
    return scene;
}

bool sameReservoir(const StoredReservoir& a, const StoredReservoir& b) {
    return a.valid == b.valid && a.triangle == b.triangle && a.bary == b.bary && a.side == b.side &&
           a.y.triangle == b.y.triangle && a.y.coords == b.y.coords && a.W == b.W && a.M == b.M &&
           a.position == b.position && a.normal == b.normal && a.domainPosition == b.domainPosition &&
           a.domainNormal == b.domainNormal;
}

bool sameReservoirs(std::span<const StoredReservoir> a, std::span<const StoredReservoir> b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), sameReservoir);
}

TEST(ReservoirHistory, ViewsOutsideTheBatchForwardTheirReservoirs) {
    TempDir dir;
    const auto s = differentiableScene(dir, twoViews(), {});
    const GradientRenderer renderer(*s);
    ReservoirHistory history = ReservoirHistory::forCameras(s->scene(), 2);
    ASSERT_EQ(history.viewCount(), 2u);
    ASSERT_EQ(history.slotCount(), 2u * 8 * 8 * 2);
    for (int v = 0; v < 2; ++v) renderer.render(restir(v, 0), history.pass(size_t(v)));
    EXPECT_EQ(history.interior().validCount(), 0u) << "a pass must not write into the history";
    for (size_t v = 0; v < 2; ++v) history.keep(v);
    history.update(s->scene(), nullptr);
    const std::vector<StoredReservoir> first(history.interiorReservoirs().begin(), history.interiorReservoirs().end());
    const size_t half = first.size() / 2;
    EXPECT_GT(history.interior().validCount(), half) << "both views lit the floor";

    // A batch of view 1 alone: view 0's half stays as it was, view 1's becomes the new pass's.
    ReservoirStore expected;
    renderer.render(restir(1, 1), {.previous = &history.interior(), .next = &expected});
    renderer.render(restir(1, 1), history.pass(1));
    history.keep(1);
    history.update(s->scene(), nullptr);
    const std::span<const StoredReservoir> after = history.interiorReservoirs();
    EXPECT_TRUE(sameReservoirs(after.first(half), std::span(first).first(half)));
    EXPECT_TRUE(sameReservoirs(after.subspan(half), expected.reservoirs()));
    EXPECT_FALSE(sameReservoirs(after.subspan(half), std::span(first).subspan(half))) << "frame 1 draws other samples";
}

TEST(ReservoirHistory, RefusesAPassOfAnotherSize) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {});
    ReservoirHistory history = ReservoirHistory::forCameras(s->scene(), 2);
    GradientRenderer(*s).render(restir(0, 0, 4), history.pass(0));
    EXPECT_THROW(history.keep(0), Error);
}

// One view: keep() and update() after each frame equal reusing a store kept by hand.
TEST(ReservoirHistory, OneViewEqualsAStoreKeptByHand) {
    TempDir dir;
    const auto s = differentiableScene(dir, floorUnderLight(), {});
    const GradientRenderer renderer(*s);
    const size_t slots = 8 * 8 * 2;
    ReservoirHistory history(std::span(&slots, 1));
    ReservoirStore previous, next;
    for (uint64_t f = 0; f < 3; ++f) {
        const Image a = renderer.render(restir(0, f), history.pass(0)).image;
        const Image b = renderer.render(restir(0, f), {.previous = &previous, .next = &next}).image;
        ASSERT_EQ(a.pixels(), b.pixels()) << "frame " << f;
        history.keep(0);
        history.update(s->scene(), nullptr);
        std::swap(previous, next);
        previous.update(s->scene());
    }
    EXPECT_TRUE(sameReservoirs(history.interiorReservoirs(), previous.reservoirs()));
}

// A film whose reservoirs cannot fit fails up front with the scene's camera named, before any
// store is allocated (16384² × 1024 spp would be ~45000 GiB); a small one is sized exactly.
TEST(ReservoirHistory, AHistoryThatCannotFitIsRefusedUpFront) {
    TempDir dir;
    json scene = floorUnderLight();
    scene["camera"]["width"] = 16384;
    scene["camera"]["height"] = 16384;
    const auto s = differentiableScene(dir, scene, {});
    try {
        ReservoirHistory::forCamera(s->scene(), 0, 1024);
        FAIL() << "expected psdr::Error";
    } catch (const Error& e) {
        EXPECT_NE(
            std::string(e.what()).find("camera: a 16384x16384 film at 1024 spp with its ReSTIR reservoirs needs about"),
            std::string::npos)
            << e.what();
    }
    EXPECT_THROW(ReservoirHistory::forCameras(s->scene(), 1024), Error);
    EXPECT_EQ(ReservoirHistory::forCamera(s->scene(), 0, 0).slotCount(), 0u);
}

}  // namespace
}  // namespace psdr::test
