// The optimisation loop as research code calls it: texture recovery for each method, the
// optimiser's bounds and non-finite handling, the learning-rate schedules.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <psdr/apps/optimize/checkpoint.h>
#include <psdr/apps/optimize/optimization_loop.h>
#include <psdr/core/error.h>
#include <psdr/core/io/scene_loader.h>
#include "optimize_fixture.h"
#include "tests/support/scenes.h"

namespace psdr::test {
namespace {

double recover(const std::string& method, int iterations, bool decorrelate) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["method"] = method;
    config["iterations"] = iterations;
    config["decorrelate_loss"] = decorrelate;
    OptimizationLoop loop(readOptimizationConfig(dir.write("config.json", config.dump(2))));
    EXPECT_NEAR(*loop.parameterError(), 0.23, 0.02);  // the grey start
    while (!loop.finished()) loop.step();
    std::printf("%s%s: parameter RMSE %.4f after %d iterations\n", method.c_str(),
                decorrelate ? " (independent ∂L/∂I)" : "", *loop.parameterError(), iterations);
    return *loop.parameterError();
}

// From the grey start (RMSE 0.23) Adam at lr 0.05 with 2 spp must reach these errors. Measured
// (seed 1, 2 threads) with ∂L/∂I from independent samples: restir 0.030 after 100 iterations (its
// default confidence cap of 2; 0.024 at cap 4, 0.025 at cap 20, 0.037 at cap 1), ris 0.052 and pt
// 0.080 after 300; the thresholds leave ~1.5× room. ReSTIR gets there first because its reused
// reservoirs put the spot's light into far more of the canvas's paths per iteration.
TEST(OptimizeLoop, RestirRecoversTheTexture) { EXPECT_LT(recover("restir", 100, true), 0.045); }
TEST(OptimizeLoop, RisRecoversTheTexture) { EXPECT_LT(recover("ris", 300, true), 0.075); }
TEST(OptimizeLoop, PtRecoversTheTexture) { EXPECT_LT(recover("pt", 300, true), 0.12); }

// "resolution" renders every view (and the targets) at another film size; a "target_scene"
// reference reads the true texture from the target scene, the same values as the image reference.
TEST(OptimizeLoop, ResolutionOverrideAndTargetSceneReference) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    const OptimizationLoop byImage(readOptimizationConfig(dir.write("image.json", config.dump(2))));
    config["resolution"] = {16, 12};
    config["reference"]["canvas.albedo"] = "target_scene";
    const OptimizationLoop byScene(readOptimizationConfig(dir.write("scene.json.config", config.dump(2))));
    EXPECT_EQ(byScene.target(0).width(), 16);
    EXPECT_EQ(byScene.target(0).height(), 12);
    EXPECT_EQ(byScene.scene().scene().cameras[0].width(), 16);
    EXPECT_EQ(*byScene.parameterError(), *byImage.parameterError());
}

// The scene and the targets in memory (a research program's own data): the same run as from the
// config's files, step for step, and clear errors for targets that do not fit or a config that
// still names files for them.
TEST(OptimizeLoop, InMemorySceneAndTargetsRunAsTheFiles) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["iterations"] = 4;
    OptimizationLoop fromFiles(readOptimizationConfig(dir.write("config.json", config.dump(2))));
    std::vector<Image> targets{fromFiles.target(0)};
    const Scene scene = loadScene(dir.path() / "scene.json");

    for (const char* key : {"scene", "target_scene", "target_spp"}) config.erase(key);
    OptimizationLoop inMemory(parseOptimizationConfig(config.dump(), dir.path()), scene, targets);
    EXPECT_EQ(*inMemory.parameterError(), *fromFiles.parameterError());
    while (!fromFiles.finished()) {
        const IterationRecord a = fromFiles.step(), b = inMemory.step();
        EXPECT_EQ(a.loss, b.loss) << "iteration " << a.iteration;
    }
    EXPECT_TRUE(inMemory.finished());
    EXPECT_EQ(inMemory.scene().parameterValues(), fromFiles.scene().parameterValues());

    const auto error = [&](const std::function<void()>& make) {
        try {
            make();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error([&] {
                  OptimizationLoop(parseOptimizationConfig(config.dump(), dir.path()), scene, {targets[0], targets[0]});
              }),
              "<in-memory config>: targets: 2 image(s) for 1 camera(s)");
    EXPECT_EQ(
        error([&] { OptimizationLoop(parseOptimizationConfig(config.dump(), dir.path()), scene, {Image(4, 4)}); }),
        "<in-memory config>: targets[0]: image is 4x4 but camera 0 of the scene is 32x32");
    config["scene"] = "scene.json";
    EXPECT_EQ(error([&] { (void)parseOptimizationConfig(config.dump(), dir.path()); }),
              "<in-memory config>: scene: the scene and the targets are given in memory: leave this out");
}

// With the image and its derivative from the same paths, the L2 gradient's expectation is
// 2(a·E[X²] − T·E[X]) for albedo a and lighting estimate X, so a noisy estimator settles below the
// truth; an independent render for ∂L/∂I removes that (PT here: 0.17 → 0.08).
TEST(OptimizeLoop, IndependentLossSamplesRemoveTheCorrelationBias) {
    EXPECT_LT(recover("pt", 300, true), 0.7 * recover("pt", 300, false));
}

// The shadow scene (tests/support/scenes.h) at 16², its occluder unrotated at x = occluderX.
nlohmann::json shadowOnlyScene(double occluderX) {
    nlohmann::json scene = shadowScene(16);
    scene["shapes"][1]["transform"] = {{"translate", {occluderX, -0.02, 0.6}}};
    return scene;
}

// The occluder's translation recovered from its shadow alone: the whole gradient is the secondary
// boundary term (the occluder is never seen). From x = −0.05 to the true 0.08 (RMSE over the three
// coordinates 0.075). Measured after 60 iterations: RIS 0.0058, ReSTIR 0.0116 with its default
// pairwise reuse weights (0.0158 with Algorithm 3's; before the reuse evaluated neighbours on the
// geometry they were made on, ReSTIR's images spiked and it ended at 0.060).
double recoverFromShadow(const std::string& method) {
    TempDir dir;
    dir.write("scene.json", shadowOnlyScene(-0.05).dump(2));
    dir.write("target.json", shadowOnlyScene(0.08).dump(2));
    const nlohmann::json config = {{"scene", "scene.json"},
                                   {"target_scene", "target.json"},
                                   {"target_spp", 256},
                                   {"parameters", {{{"name", "occluder.translate"}, {"lr", 0.004}}}},
                                   {"reference", {{"occluder.translate", {0.08, -0.02, 0.6}}}},
                                   {"loss", "l2"},
                                   {"iterations", 60},
                                   {"method", method},
                                   {"spp", 4},
                                   {"secondary_samples", 8192},
                                   {"candidates", 4},
                                   {"burn_in", 4},
                                   {"seed", 1},
                                   {"snapshot_every", 1000}};
    OptimizationLoop loop(readOptimizationConfig(dir.write("config.json", config.dump(2))));
    EXPECT_NEAR(*loop.parameterError(), 0.075, 1e-3);
    while (!loop.finished()) loop.step();
    std::printf("shadow-only translation, %s: parameter RMSE %.4f after 60 iterations (start 0.075)\n", method.c_str(),
                *loop.parameterError());
    return *loop.parameterError();
}

// Resume is exact for shape parameters with ReSTIR too: the checkpoint carries the edge
// reservoirs, the reservoirs' domains and the parameters before the last update (whose geometry
// the reuse evaluates neighbours on). 3 + write/read checkpoint + 3 iterations against 6.
TEST(OptimizeLoop, ShapeResumeWithRestirIsExact) {
    TempDir dir;
    dir.write("scene.json", shadowOnlyScene(-0.05).dump(2));
    dir.write("target.json", shadowOnlyScene(0.08).dump(2));
    nlohmann::json config = {{"scene", "scene.json"},
                             {"target_scene", "target.json"},
                             {"target_spp", 16},
                             {"parameters", {{{"name", "occluder.translate"}, {"lr", 0.004}}}},
                             {"loss", "l2"},
                             {"iterations", 6},
                             {"method", "restir"},
                             {"spp", 2},
                             {"candidates", 2},
                             {"burn_in", 2},
                             {"seed", 3},
                             {"snapshot_every", 1000}};
    const std::filesystem::path file = dir.write("config.json", config.dump(2));
    OptimizationLoop whole(readOptimizationConfig(file));
    while (!whole.finished()) whole.step();
    OptimizationLoop first(readOptimizationConfig(file));
    for (int i = 0; i < 3; ++i) first.step();
    writeCheckpoint(first.checkpoint(), dir.path() / "checkpoint.cbor");
    OptimizationLoop second(readOptimizationConfig(file));
    second.restore(readCheckpoint(dir.path() / "checkpoint.cbor"));
    while (!second.finished()) second.step();
    const std::vector<float> a = whole.scene().parameterValues(), b = second.scene().parameterValues();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
    EXPECT_NE(a[0], -0.05f);
}

TEST(OptimizeLoop, RisRecoversATranslationFromItsShadowOnly) { EXPECT_LT(recoverFromShadow("ris"), 0.015); }
TEST(OptimizeLoop, RestirRecoversATranslationFromItsShadowOnly) { EXPECT_LT(recoverFromShadow("restir"), 0.03); }

// A sphere of 162 vertices seen by three cameras under an area light, its vertex positions
// optimised towards an ellipsoid (the same mesh stretched by 1.3 along x): the target's object-
// space vertices are the reference, so the parameter error is the per-vertex RMS distance to the
// target mesh. Every gradient term (interior, primary, pixel, secondary) and the large-steps
// preconditioner; RIS, 4 spp.
nlohmann::json blobScene(double stretchX) {
    nlohmann::json cameras = nlohmann::json::array();
    for (int v = 0; v < 3; ++v) {
        const double phi = 2.0 * M_PI * v / 3.0;
        cameras.push_back({{"eye", {1.6 * std::cos(phi), 1.6 * std::sin(phi), 0.9}},
                           {"target", {0, 0, 0.3}},
                           {"up", {0, 0, 1}},
                           {"fov_y_deg", 35},
                           {"width", 32},
                           {"height", 32}});
    }
    return {
        {"cameras", cameras},
        {"materials",
         {{"white", {{"type", "diffuse"}, {"albedo", 0.7}}}, {"floor", {{"type", "diffuse"}, {"albedo", 0.4}}}}},
        {"shapes",
         {{{"name", "floor"}, {"type", "rectangle"}, {"size", {6, 6}}, {"material", "floor"}},
          {{"name", "blob"},
           {"type", "sphere"},
           {"radius", 0.25},
           {"subdivisions", 2},
           {"material", "white"},
           {"transform", {{"translate", {0, 0, 0.3}}, {"scale", {stretchX, 1, 1}}}}},
          {{"name", "light"},
           {"type", "rectangle"},
           {"size", {1, 1}},
           {"emitter", {{"radiance", {6, 6, 6}}}},
           {"transform", {{"translate", {0.4, 0.3, 2.0}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
}

TEST(OptimizeLoop, MultiViewVertexOptimisationApproachesTheTargetMesh) {
    TempDir dir;
    // The start's vertex parameters are object-space positions with scale 1; the target bakes the
    // stretch into them, so both scenes have scale 1 and the reference is the stretched mesh.
    const auto target = loadJsonScene(dir, blobScene(1.3));
    std::vector<float> reference;
    for (const Vec3& p : target->scene.shapes[1].mesh.objectPositions) {
        const Vec3 stretched = p * Vec3(1.3f, 1.0f, 1.0f);
        reference.insert(reference.end(), {stretched.x, stretched.y, stretched.z});
    }
    nlohmann::json targetScene = blobScene(1.0);
    targetScene["shapes"][1]["transform"]["scale"] = {1.3, 1, 1};
    dir.write("scene.json", blobScene(1.0).dump(2));
    dir.write("target.json", targetScene.dump(2));
    const nlohmann::json config = {
        {"scene", "scene.json"},
        {"target_scene", "target.json"},
        {"target_spp", 128},
        {"parameters", {{{"name", "blob.vertices"}, {"lr", 0.002}, {"large_steps", {{"lambda", 10}}}}}},
        {"reference", {{"blob.vertices", reference}}},
        {"loss", "l2"},
        {"iterations", 40},
        {"method", "ris"},
        {"spp", 4},
        {"candidates", 4},
        {"seed", 1},
        {"snapshot_every", 1000}};
    OptimizationLoop loop(readOptimizationConfig(dir.write("config.json", config.dump(2))));
    const double start = *loop.parameterError();
    while (!loop.finished()) loop.step();
    // Measured: 0.0250 -> 0.0119.
    std::printf("multi-view vertex optimisation: per-vertex RMS distance to the target %.4f -> %.4f in 40 iterations\n",
                start, *loop.parameterError());
    EXPECT_LT(*loop.parameterError(), 0.6 * start);
}

TEST(Optimizer, AdamStepsByTheLearningRateAndRespectsBounds) {
    Optimizer adam(OptimizerConfig{}, {0.1, 0.1, 0.1}, {0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f});
    std::vector<float> theta = {0.5f, 0.05f, 0.5f};
    const std::vector<double> g = {2.0, 1.0, std::nan("")};
    EXPECT_EQ(adam.step(theta, g, 1.0), 1u);
    EXPECT_NEAR(theta[0], 0.4f, 1e-6f);  // the first Adam step is lr · sign(g)
    EXPECT_EQ(theta[1], 0.0f);           // clamped at the lower bound
    EXPECT_EQ(theta[2], 0.5f);           // the non-finite entry is not applied ...
    EXPECT_EQ(adam.state().m[2], 0.0);   // ... and leaves its moments alone
    Optimizer sgd(OptimizerConfig{OptimizerConfig::Type::SGD}, {0.1}, {-10.0f}, {10.0f});
    std::vector<float> x = {1.0f};
    sgd.step(x, std::vector<double>{3.0}, 0.5);
    EXPECT_NEAR(x[0], 1.0f - 0.15f, 1e-6f);
}

TEST(Optimizer, Schedules) {
    LearningRateSchedule step{LearningRateSchedule::Type::Step, 10, 0.5};
    EXPECT_EQ(step.scale(9), 1.0);
    EXPECT_EQ(step.scale(10), 0.5);
    EXPECT_EQ(step.scale(25), 0.25);
    LearningRateSchedule exponential{LearningRateSchedule::Type::Exponential, 2, 0.81};
    EXPECT_NEAR(exponential.scale(1), 0.9, 1e-12);
    EXPECT_EQ(LearningRateSchedule{}.scale(1000), 1.0);
}

}  // namespace
// A checkpoint must be a regular file: a FIFO blocked the resume and /dev/zero never ended.
TEST(Checkpoint, SpecialFilesAreRefused) {
    TempDir dir;
    const std::filesystem::path fifo = dir.path() / "checkpoint.cbor";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    for (const std::filesystem::path& path : {fifo, std::filesystem::path("/dev/zero")}) {
        try {
            readCheckpoint(path);
            ADD_FAILURE() << "no error for " << path;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path.string() + ": not a regular file"), std::string::npos)
                << e.what();
        }
    }
}

}  // namespace psdr::test
