// Shape optimisation aids: the Laplacian penalty's gradient against central differences, the
// penalty falling under plain gradient steps on a noisy mesh, the large-steps preconditioner, the
// flipped/degenerate triangle guard, and a loop step that flips triangles being reported without
// stopping the run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <psdr/apps/optimize/large_steps.h>
#include <psdr/apps/optimize/mesh_laplacian.h>
#include <psdr/apps/optimize/optimization_loop.h>
#include <psdr/apps/optimize/triangle_guard.h>
#include <psdr/core/error.h>
#include <psdr/core/mesh.h>
#include "optimize_fixture.h"

namespace psdr::test {
namespace {

std::vector<float> flat(const std::vector<Vec3>& positions) {
    std::vector<float> xyz;
    for (const Vec3& p : positions) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    return xyz;
}

// A 162-vertex sphere (its curvature alone gives R > 0) with every coordinate moved by up to ±0.05.
TriangleMesh noisySphere() {
    TriangleMesh sphere = makeSphere(1.0f, 2);
    Rng rng(3, 0, 0, 0, 0);
    for (Vec3& p : sphere.objectPositions) p += 0.1f * (Vec3(rng.next(), rng.next(), rng.next()) - 0.5f);
    return sphere;
}

class Laplacian : public testing::TestWithParam<LaplacianWeights> {};

// R is quadratic, so central differences are exact up to rounding when x ± h is exact in float:
// coordinates on a 2^-12 grid and h = 2^-10; R is summed in double.
TEST_P(Laplacian, GradientMatchesCentralDifferences) {
    const TriangleMesh mesh = noisySphere();
    const MeshLaplacian laplacian(mesh.objectPositions, mesh.triangles, GetParam());
    EXPECT_EQ(laplacian.skippedFaces(), 0u);
    const double weight = 3.0, h = std::ldexp(1.0, -10);
    std::vector<float> x = flat(mesh.objectPositions);
    for (float& v : x) v = std::ldexp(std::round(std::ldexp(v, 12)), -12);
    std::vector<double> gradient(x.size(), 0.0);
    const double value = laplacian.addGradient(x, weight, gradient);
    EXPECT_DOUBLE_EQ(value, laplacian.penalty(x, weight));
    double largest = 0.0, worst = 0.0;
    for (double g : gradient) largest = std::max(largest, std::abs(g));
    for (size_t k = 0; k < x.size(); ++k) {
        const float x0 = x[k];
        x[k] = float(x0 + h);
        const double plus = laplacian.penalty(x, weight);
        x[k] = float(x0 - h);
        const double minus = laplacian.penalty(x, weight);
        x[k] = x0;
        worst = std::max(worst, std::abs((plus - minus) / (2.0 * h) - gradient[k]));
    }
    std::printf("R = %.6g, max |dR/dx| = %.4g, max |FD - analytic| = %.3g over %zu coordinates\n", value, largest,
                worst, x.size());
    EXPECT_GT(largest, 1e-3);
    EXPECT_LT(worst, 1e-9 * largest);
}

// Rows of L sum to zero, so moving the whole mesh costs nothing.
TEST_P(Laplacian, IgnoresTranslation) {
    const TriangleMesh mesh = noisySphere();
    const MeshLaplacian laplacian(mesh.objectPositions, mesh.triangles, GetParam());
    std::vector<float> x = flat(mesh.objectPositions);
    const double before = laplacian.penalty(x, 1.0);
    for (size_t k = 0; k < x.size(); k += 3) x[k] += 0.5f;
    EXPECT_NEAR(laplacian.penalty(x, 1.0), before, 1e-5 * before);
}

TEST_P(Laplacian, NoisyMeshPenaltyDecreasesUnderGradientSteps) {
    const TriangleMesh mesh = noisySphere();
    const MeshLaplacian laplacian(mesh.objectPositions, mesh.triangles, GetParam());
    std::vector<float> x = flat(mesh.objectPositions);
    const double weight = 1.0, stepSize = 0.1 * double(laplacian.vertexCount());  // ∇R carries a 1/N
    const double start = laplacian.penalty(x, weight);
    double previous = start;
    for (int step = 0; step < 5; ++step) {
        std::vector<double> gradient(x.size(), 0.0);
        laplacian.addGradient(x, weight, gradient);
        for (size_t k = 0; k < x.size(); ++k) x[k] -= float(stepSize * gradient[k]);
        const double now = laplacian.penalty(x, weight);
        EXPECT_LT(now, previous) << "step " << step;
        previous = now;
    }
    std::printf("penalty %.4g -> %.4g after 5 steps\n", start, previous);
    EXPECT_LT(previous, 0.75 * start);
}

INSTANTIATE_TEST_SUITE_P(Weights, Laplacian, testing::Values(LaplacianWeights::Uniform, LaplacianWeights::Cotangent),
                         [](const auto& info) {
                             return info.param == LaplacianWeights::Uniform ? "Uniform" : "Cotangent";
                         });

TEST(LaplacianMesh, NonManifoldFacesAreSkippedNotFatal) {
    // Three triangles on the edge (0, 1): OpenMesh's halfedges take two of them.
    const std::vector<Vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    const MeshLaplacian laplacian(positions, triangles, LaplacianWeights::Cotangent);
    EXPECT_EQ(laplacian.skippedFaces(), 1u);
    EXPECT_TRUE(std::isfinite(laplacian.penalty(flat(positions), 1.0)));
}

// y = (I + λL)⁻¹ g solves the system, keeps Σ g (the rows of L sum to zero) and spreads a spike
// over its neighbourhood; a gradient with a non-finite entry is left for the optimiser to skip.
TEST(LargeSteps, SolvesTheSystemAndSpreadsASpike) {
    const TriangleMesh sphere = makeSphere(1.0f, 2);
    const MeshLaplacian adjacency(sphere.objectPositions, sphere.triangles, LaplacianWeights::Uniform);
    const double lambda = 10.0;
    const LargeStepsPreconditioner preconditioner(adjacency, lambda);
    const size_t n = adjacency.vertexCount();
    std::vector<double> g(3 * n, 0.0);
    g[0] = 1.0;  // x of vertex 0
    std::vector<double> y = g;
    preconditioner.apply(y);
    double residual = 0.0, sum = 0.0;
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) {
            double laplacian = double(adjacency.neighbours(i).size()) * y[3 * i + c];
            for (const uint32_t j : adjacency.neighbours(i)) laplacian -= y[3 * j + c];
            residual = std::max(residual, std::abs(y[3 * i + c] + lambda * laplacian - g[3 * i + c]));
            if (c == 0) sum += y[3 * i];
        }
    std::printf("spike 1 -> %.4f at its vertex, %.4f at a neighbour; residual %.2g\n", y[0],
                y[3 * adjacency.neighbours(0)[0]], residual);
    EXPECT_LT(residual, 1e-12);
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_LT(y[0], 0.2);
    for (const uint32_t j : adjacency.neighbours(0)) EXPECT_GT(y[3 * j], 0.0);
    EXPECT_EQ(y[1], 0.0);  // the y and z columns stay zero

    std::vector<double> bad = g;
    bad[4] = std::nan("");
    preconditioner.apply(bad);
    EXPECT_EQ(bad[0], 1.0);
}

TEST(TriangleGuard, CountsFlippedAndDegenerateTriangles) {
    const TriangleMesh quad = makeRectangle(1.0f, 1.0f);  // (0,1,2) and (0,2,3), normal +z
    const TriangleGuard guard(quad.objectPositions, quad.triangles);
    std::vector<float> x = flat(quad.objectPositions);
    EXPECT_EQ(guard.check(x), TriangleIssues{});
    x[3 * 1 + 0] = -1.5f;  // vertex 1 across the diagonal: triangle (0,1,2) turns over
    EXPECT_EQ(guard.check(x), (TriangleIssues{1, 0}));
    x = flat(quad.objectPositions);
    x[3 * 3 + 0] = x[3 * 3 + 1] = 0.0f;  // vertex 3 onto the diagonal (0,2): zero area
    EXPECT_EQ(guard.check(x), (TriangleIssues{0, 1}));
}

// A 3×3 grid floor whose centre vertex sits off-centre, lit from behind the camera.
nlohmann::json gridScene() {
    return {{"camera",
             {{"eye", {0, 0, 3}},
              {"target", {0, 0, 0}},
              {"up", {0, 1, 0}},
              {"fov_y_deg", 50},
              {"width", 16},
              {"height", 16}}},
            {"materials", {{"white", {{"type", "diffuse"}, {"albedo", {0.7, 0.7, 0.7}}}}}},
            {"shapes",
             {{{"name", "grid"}, {"type", "mesh"}, {"file", "grid.obj"}, {"material", "white"}},
              {{"name", "light"},
               {"type", "rectangle"},
               {"size", {1, 1}},
               {"emitter", {{"radiance", {16, 16, 16}}}},
               {"transform", {{"translate", {0, 0, 4}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
}

const char* const kGridObj =
    "v -1 -1 0\nv 0 -1 0\nv 1 -1 0\nv -1 0 0\nv 0.4 0.3 0\nv 1 0 0\nv -1 1 0\nv 0 1 0\nv 1 1 0\n"
    "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\nf 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";

// A loop optimising grid.vertices (described by `parameter`, its name added here) against a target
// rendered from the start scene, for `iterations` RIS iterations at 1 spp.
std::unique_ptr<OptimizationLoop> gridLoop(const TempDir& dir, nlohmann::json parameter,
                                           const nlohmann::json& optimizer, int iterations) {
    dir.write("grid.obj", kGridObj);
    dir.write("scene.json", gridScene().dump(2));
    parameter["name"] = "grid.vertices";
    const nlohmann::json config = {
        {"scene", "scene.json"},  {"target_scene", "scene.json"}, {"target_spp", 4}, {"parameters", {parameter}},
        {"optimizer", optimizer}, {"iterations", iterations},     {"method", "ris"}, {"spp", 1}};
    return std::make_unique<OptimizationLoop>(readOptimizationConfig(dir.write("config.json", config.dump(2))));
}

// A heavy Laplacian penalty with a large SGD step throws the centre past its neighbours, which
// flips the triangles around it.
TEST(OptimizeShape, FlippingStepIsReportedAndTheRunContinues) {
    TempDir dir;
    const auto loop = gridLoop(dir, {{"lr", 1.0}, {"laplacian", {{"weight", 10.0}}}}, {{"type", "sgd"}}, 3);
    EXPECT_EQ(loop->triangleIssues(), TriangleIssues{});
    testing::internal::CaptureStderr();
    const IterationRecord first = loop->step();
    const std::string warning = testing::internal::GetCapturedStderr();
    const TriangleIssues issues = loop->triangleIssues();
    std::printf("after one step: %zu flipped, %zu degenerate; %s", issues.flipped, issues.degenerate, warning.c_str());
    EXPECT_GT(issues.flipped, 0u);
    EXPECT_NE(warning.find("config.json: parameters[0]: after iteration 0, "), std::string::npos) << warning;
    EXPECT_NE(warning.find("triangles of grid.vertices are flipped"), std::string::npos) << warning;
    EXPECT_TRUE(std::isfinite(first.loss));
    // The records (loss.csv's regularization/flipped/degenerate) describe the start of each
    // iteration: nothing flipped before the first update, the reported issues after it.
    EXPECT_EQ(first.triangles, TriangleIssues{});
    const IterationRecord second = loop->step();
    EXPECT_EQ(second.triangles, issues);
    EXPECT_TRUE(second.regularization > 0.0 && std::isfinite(second.regularization));
    EXPECT_TRUE(first.regularization >= 0.0 && std::isfinite(first.regularization));
    while (!loop->finished()) EXPECT_TRUE(std::isfinite(loop->step().loss));
    for (float v : loop->scene().parameterValues()) EXPECT_TRUE(std::isfinite(v));
    EXPECT_EQ(loop->skippedGradients(), 0u);
}

// The large-steps preconditioner with Adam: the run moves the vertices and everything stays finite.
TEST(OptimizeShape, LargeStepsRunOnTheGrid) {
    TempDir dir;
    const auto loop = gridLoop(dir, {{"lr", 0.01}, {"large_steps", {{"lambda", 5.0}}}}, {{"type", "adam"}}, 2);
    const std::vector<float> start = loop->scene().parameterValues();
    while (!loop->finished()) EXPECT_TRUE(std::isfinite(loop->step().loss));
    const std::vector<float> end = loop->scene().parameterValues();
    for (float v : end) EXPECT_TRUE(std::isfinite(v));
    EXPECT_NE(start, end);
}

TEST(OptimizeShape, ShapeAidsOnANonVertexParameterAreErrors) {
    for (const auto& [field, value] : {std::pair("laplacian", nlohmann::json{{"weight", 1.0}}),
                                       std::pair("large_steps", nlohmann::json{{"lambda", 1.0}})}) {
        TempDir dir;
        nlohmann::json config = writeCanvasProblem(dir);
        config["parameters"][0][field] = value;
        try {
            OptimizationLoop loop(readOptimizationConfig(dir.write("config.json", config.dump(2))));
            ADD_FAILURE() << field << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("config.json: parameters[0]." + std::string(field) +
                                                 ": only <shape>.vertices"),
                      std::string::npos)
                << e.what();
        }
    }
}

}  // namespace
}  // namespace psdr::test
