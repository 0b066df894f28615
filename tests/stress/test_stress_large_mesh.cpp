// A sphere of 1,310,720 triangles (20·4^8) on the floor under the light: loads, builds, renders
// and differentiates (its vertices) with finite results by every estimator.
#include <gtest/gtest.h>

#include <psdr/core/resources.h>
#include "stress_util.h"
#include "tests/support/scenes.h"

namespace psdr::test {
namespace {

TEST(StressLargeMesh, MillionTriangleSphere) {
    TempDir dir;
    nlohmann::json scene = floorUnderLight();
    scene["shapes"].push_back({{"name", "ball"},
                               {"type", "sphere"},
                               {"radius", 0.2},
                               {"subdivisions", 8},
                               {"material", "floor"},
                               {"transform", {{"translate", {0.3, 0.2, 0.2}}}}});
    const Timer timer;
    auto s = differentiableScene(dir, scene, {"ball.vertices", "floor.albedo"});
    EXPECT_EQ(s->scene().shapes[2].mesh.triangles.size(), 1310720u);
    const EstimatorRun run = runAllEstimators(*s, 1);
    EXPECT_GT(imageMean(run.pt), 0.0);
    std::printf("[ measured ] 1.31M-triangle sphere: load, build and all estimators in %.1f s\n", timer.seconds());
}

}  // namespace
}  // namespace psdr::test
