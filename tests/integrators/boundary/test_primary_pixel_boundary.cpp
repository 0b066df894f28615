// Primary- and pixel-boundary terms (paper §5.1, §6; docs/derivations.md §3.1-3.2) against exact
// references. Scenes are made of Lambertian emitters only, so a pixel's value is
// L_occ·A + L_bg·(1 − A) with A the exact area of the projected occluder polygon inside the pixel
// (polygon clipping in double), and dI/dθ = (L_occ − L_bg)·dA/dθ by central differences of A — an
// exact reference for translation, in-plane rotation, scaling and moving one vertex on the
// silhouette. Per-pixel z-tests over 24 independent seeds: |z| < 5 on every pixel (256 pixels × 3
// channels: false alarm < 2e-4), mean z² < 1.6. Also: interior + pixel boundary of a textured plane
// moving along its normal against central differences with common random numbers, and a 24-vertex
// cube against a welded 8-vertex cube (identical derivative images: welding leaves no spurious
// boundary edges).
#include <gtest/gtest.h>

#include <fstream>

#include <psdr/core/transform.h>
#include <psdr/integrators/pipeline/central_difference.h>
#include <psdr/integrators/pipeline/frame_sequence.h>
#include "tests/support/analytic.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using nlohmann::json;

constexpr int kSize = 16;
const double kOccluder[3] = {3.0, 2.0, 0.5}, kBackground[3] = {1.0, 1.5, 2.0};

json camera() {
    return {
        {"eye", {0.1, 0.05, 5}}, {"target", {0.1, 0.05, 0}}, {"fov_y_deg", 30}, {"width", kSize}, {"height", kSize}};
}

// A 1×1 emissive square at depth 1 in front of a 6×6 emissive background, seen from z = 5.
json occluderScene(json transform) {
    return {{"camera", camera()},
            {"shapes",
             {{{"name", "background"},
               {"type", "rectangle"},
               {"size", {6, 6}},
               {"emitter", {{"radiance", {kBackground[0], kBackground[1], kBackground[2]}}}}},
              {{"name", "occluder"},
               {"type", "rectangle"},
               {"size", {1, 1}},
               {"emitter", {{"radiance", {kOccluder[0], kOccluder[1], kOccluder[2]}}}},
               {"transform", transform}}}}};
}

// Area of the convex polygon `poly` (film space) inside pixel (x, y), by Sutherland–Hodgman.
double coverage(std::vector<glm::dvec2> poly, int x, int y) {
    auto clip = [&](int axis, double bound, bool keepBelow) {
        std::vector<glm::dvec2> out;
        for (size_t i = 0; i < poly.size(); ++i) {
            const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
            const bool ina = keepBelow ? a[axis] <= bound : a[axis] >= bound;
            const bool inb = keepBelow ? b[axis] <= bound : b[axis] >= bound;
            if (ina) out.push_back(a);
            if (ina != inb) out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
        }
        poly = out;
    };
    clip(0, x, false), clip(0, x + 1, true), clip(1, y, false), clip(1, y + 1, true);
    double area = 0.0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        area += a.x * b.y - b.x * a.y;
    }
    return 0.5 * std::abs(area);
}

// The occluder's projected corners for object corners and a transform (double precision).
std::vector<glm::dvec2> projected(const Camera& cam, const Transform& t, const std::vector<glm::dvec3>& corners) {
    const double a = glm::radians(double(t.angleDegrees));
    std::vector<glm::dvec2> out;
    for (const glm::dvec3& c : corners) {
        const glm::dvec3 s = c * glm::dvec3(t.scale);
        // Rotation about +z (the tests rotate in the image plane).
        const glm::dvec3 r(s.x * std::cos(a) - s.y * std::sin(a), s.x * std::sin(a) + s.y * std::cos(a), s.z);
        const glm::dvec3 d = r + glm::dvec3(t.translate) - glm::dvec3(cam.eye());
        const double z = glm::dot(d, glm::dvec3(cam.forward())), tn = std::tan(glm::radians(15.0));
        const double px = glm::dot(d, glm::dvec3(cam.right())) / (z * tn),
                     py = glm::dot(d, glm::dvec3(cam.up())) / (z * tn);
        out.push_back({(px + 1.0) * 0.5 * kSize, (1.0 - py) * 0.5 * kSize});
    }
    return out;
}

const std::vector<glm::dvec3> kSquare = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};

// Runs the derivative pipeline over seeds and z-tests every pixel against (L_occ − L_bg)·dA/dθ,
// with dA/dθ from `areaDerivative(x, y)`; `terms` selects which terms are summed.
template <class AreaDerivative>
void expectBoundaryDerivative(const json& scene, const std::string& parameter, const std::string& selector,
                              GradientTerms terms, double occluderWeight, double backgroundWeight,
                              AreaDerivative areaDerivative) {
    TempDir dir;
    const auto s = differentiableScene(dir, scene, {parameter});
    const ad::ParamIndex k = s->parameters().scalarIndex(selector);
    const auto stats = statisticsOverRuns(24, 10, [&](uint64_t seed) {
        GradientOptions o;
        o.method = Method::PT;
        o.spp = 2;
        o.seed = seed;
        o.showProgress = false;
        o.terms = terms;
        // 4× the default boundary samples, so that pixels an edge only grazes are reached too.
        o.primarySamples = o.pixelSamples = 4 * kSize * kSize * o.spp;
        return GradientRenderer(*s).derivativeImage(k, o).image;
    });
    struct Entry {
        double mean, standardError, reference;
    };
    std::vector<Entry> entries;
    double largest = 0.0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const double dA = areaDerivative(x, y);
            for (int c = 0; c < 3; ++c) {
                const double ref = (occluderWeight * kOccluder[c] - backgroundWeight * kBackground[c]) * dA;
                const PixelStatistics& p = stats[size_t(y * kSize + x)];
                entries.push_back({p.mean[c], p.standardError[c], ref});
                largest = std::max(largest, std::abs(ref));
            }
        }
    // A pixel that no boundary sample reached in any run (an edge clipping a corner of it) has no
    // error estimate: there the reference must be below 1% of the largest per-pixel derivative.
    ZTest z;
    for (const Entry& e : entries) {
        if (e.standardError == 0.0) EXPECT_LT(std::abs(e.mean - e.reference), 0.01 * largest) << selector;
        else
            z.add(e.mean, e.standardError, e.reference);
    }
    EXPECT_GT(largest, 0.1) << selector;
    EXPECT_LT(z.maxAbsZ, 5.0) << selector;
    EXPECT_LT(z.meanZ2(), 1.6) << selector;
}

// dA/dθ for the occluder with transform `t0` perturbed by `perturb(t, h)`, corners `corners(h)`.
template <class Perturb>
auto areaDerivativeOf(const json& scene, Perturb perturb, double h) {
    TempDir dir;
    const auto s = loadJsonScene(dir, scene);
    const Camera cam = s->scene.cameras[0];
    const Transform t0 = s->scene.shapes[1].mesh.transform;
    return [=](int x, int y) {
        Transform plus = t0, minus = t0;
        std::vector<glm::dvec3> cp = kSquare, cm = kSquare;
        perturb(plus, cp, h);
        perturb(minus, cm, -h);
        return (coverage(projected(cam, plus, cp), x, y) - coverage(projected(cam, minus, cm), x, y)) / (2.0 * h);
    };
}

const json kPose = {{"translate", {0.13, -0.07, 1.0}},
                    {"rotate", {{"axis", {0, 0, 1}}, {"angle_deg", 20}}},
                    {"scale", {1.1, 0.9, 1.0}}};
const GradientTerms kAll{.interior = true, .primary = true, .pixel = true};

TEST(Boundary, TranslationInThePlaneAllTerms) {
    const json scene = occluderScene(kPose);
    expectBoundaryDerivative(scene, "occluder.translate", "occluder.translate.x", kAll, 1.0, 1.0,
                             areaDerivativeOf(
                                 scene, [](Transform& t, auto&, double h) { t.translate.x += float(h); }, 1e-3));
}

TEST(Boundary, TranslationSplitsIntoPixelAndPrimaryTerms) {
    // In material form the pixel boundary carries the occluder's radiance across pixel borders
    // (L_occ·dA/dθ) and the primary boundary uncovers or covers the background (−L_bg·dA/dθ).
    const json scene = occluderScene(kPose);
    const auto dA = areaDerivativeOf(
        scene, [](Transform& t, auto&, double h) { t.translate.y += float(h); }, 1e-3);
    expectBoundaryDerivative(scene, "occluder.translate", "occluder.translate.y", GradientTerms{.pixel = true}, 1.0,
                             0.0, dA);
    expectBoundaryDerivative(scene, "occluder.translate", "occluder.translate.y", GradientTerms{.primary = true}, 0.0,
                             1.0, dA);
}

TEST(Boundary, DepthTranslationNeedsTheInteriorTermToo) {
    const json scene = occluderScene(kPose);
    expectBoundaryDerivative(scene, "occluder.translate", "occluder.translate.z", kAll, 1.0, 1.0,
                             areaDerivativeOf(
                                 scene, [](Transform& t, auto&, double h) { t.translate.z += float(h); }, 1e-3));
}

TEST(Boundary, RotationInThePlane) {
    const json scene = occluderScene(kPose);
    expectBoundaryDerivative(scene, "occluder.rotate", "occluder.rotate", kAll, 1.0, 1.0,
                             areaDerivativeOf(
                                 scene, [](Transform& t, auto&, double h) { t.angleDegrees += float(h); }, 1e-2));
}

TEST(Boundary, Scaling) {
    const json scene = occluderScene(kPose);
    expectBoundaryDerivative(scene, "occluder.scale", "occluder.scale.x", kAll, 1.0, 1.0,
                             areaDerivativeOf(
                                 scene, [](Transform& t, auto&, double h) { t.scale.x += float(h); }, 1e-3));
}

TEST(Boundary, OneVertexOnTheSilhouette) {
    const json scene = occluderScene(kPose);
    // Object vertex 2 is (0.5, 0.5, 0): move it along object x.
    expectBoundaryDerivative(scene, "occluder.vertices", "occluder.vertices[2].x", kAll, 1.0, 1.0,
                             areaDerivativeOf(
                                 scene, [](Transform&, std::vector<glm::dvec3>& c, double h) { c[2].x += h; }, 1e-3));
}

// A textured plane filling the view under a constant environment: with no silhouette in view,
// interior + pixel boundary is the whole derivative. The reference is central differences of
// high-spp renders with common random numbers (the texture is bilinear, so with the same samples
// the image changes smoothly and the differences have little noise). Returns how many values had
// a clear derivative (|fd| > 0.005).
int expectPlaneMatchesCentralDifferences(const std::string& block, const std::string& selector, float h) {
    TempDir dir;
    Image texture(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) texture(x, y) = Color(0.2f + 0.2f * x, 0.9f - 0.2f * y, 0.5f);
    writeImage(texture, dir.path() / "paint.exr");
    writeImage(Image(8, 4, Color(1.0f)), dir.path() / "sky.exr");
    const json scene = {{"camera", camera()},
                        {"materials", {{"paint", {{"type", "diffuse"}, {"albedo", {{"texture", "paint.exr"}}}}}}},
                        {"shapes",
                         {{{"name", "plane"},
                           {"type", "rectangle"},
                           {"size", {4, 4}},
                           {"material", "paint"},
                           {"transform", {{"translate", {0.0, 0.0, 0.5}}}}}}},
                        {"envmap", {{"file", "sky.exr"}}}};
    auto s = differentiableScene(dir, scene, {block});
    const ad::ParamIndex k = s->parameters().scalarIndex(selector);
    GradientOptions o;
    o.method = Method::PT;
    o.showProgress = false;
    o.spp = 4096;
    const Image fd = centralDifference(*s, k, o, h).image;
    const auto stats = statisticsOverRuns(16, 50, [&](uint64_t seed) {
        GradientOptions g;
        g.method = Method::PT;
        g.spp = 16;
        g.seed = seed;
        g.showProgress = false;
        g.terms = GradientTerms{.interior = true, .pixel = true};
        return GradientRenderer(*s).derivativeImage(k, g).image;
    });
    int compared = 0;
    for (size_t i = 0; i < fd.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c) {
            // The FD estimate's own noise is bounded by the texture's change over 4096 samples
            // (its maximal slope times the footprint shift); 2% of |fd| + 4e-3 covers it.
            const double tolerance = 5.0 * stats[i].standardError[c] + 0.02 * std::abs(fd[i][c]) + 4e-3;
            EXPECT_NEAR(stats[i].mean[c], fd[i][c], tolerance) << selector << " pixel " << i << " channel " << c;
            compared += std::abs(fd[i][c]) > 0.005;
        }
    return compared;
}

// The plane moving along its normal.
TEST(Boundary, PlaneFillingTheViewMovingAlongItsNormal) {
    EXPECT_GT(expectPlaneMatchesCentralDifferences("plane.translate", "plane.translate.z", 2e-3f), 300);
}

// One corner (outside the view) displaced along the start normal: the plane tilts
// (`<shape>.displacement`, docs/gradients.md).
TEST(Boundary, PlaneCornerDisplacedAlongItsNormal) {
    EXPECT_GT(expectPlaneMatchesCentralDifferences("plane.displacement", "plane.displacement[2]", 2e-3f), 100);
}

// The primary-boundary estimate with the background lit through light sampling: PT, RIS and
// ReSTIR (reusing the interior store over frames, Alg. 5) must agree in expectation. A lit diffuse
// floor behind an emissive square, several lights; per-pixel z-tests between methods over runs.
TEST(Boundary, PrimaryBoundaryIsUnbiasedWithAndWithoutReuse) {
    TempDir dir;
    json scene = occluderScene(kPose);
    scene["materials"] = {{"floor", {{"type", "diffuse"}, {"albedo", {0.6, 0.5, 0.4}}}}};
    scene["shapes"][0] = {{"name", "floor"}, {"type", "rectangle"}, {"size", {6, 6}}, {"material", "floor"}};
    for (int i = 0; i < 3; ++i)
        scene["shapes"].push_back({{"name", "light" + std::to_string(i)},
                                   {"type", "rectangle"},
                                   {"size", {0.3, 0.3}},
                                   {"emitter", {{"radiance", {20.0 + 20.0 * i, 30.0, 15.0}}}},
                                   {"transform",
                                    {{"translate", {-1.0 + 1.0 * i, 0.8 - 0.8 * i, 2.5}},
                                     {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}});
    const auto s = differentiableScene(dir, scene, {"occluder.translate"});
    const ad::ParamIndex k = s->parameters().scalarIndex("occluder.translate.x");
    auto primary = [&](Method method, uint64_t seed0) {
        return statisticsOverRuns(24, seed0, [&](uint64_t seed) {
            GradientOptions o;
            o.method = method;
            o.spp = 2;
            o.ris.candidates = 2;
            o.seed = seed;
            o.showProgress = false;
            o.terms = GradientTerms{.primary = true};
            o.primarySamples = 4 * kSize * kSize * o.spp;
            SequenceOptions sequence;
            sequence.frames = method == Method::ReSTIR ? 4 : 1;
            return derivativeSequence(*s, k, o, sequence).last;
        });
    };
    const auto pt = primary(Method::PT, 300), ris = primary(Method::RIS, 400), restir = primary(Method::ReSTIR, 500);
    ZTest risVsPT, restirVsPT;
    double largest = 0.0;
    for (size_t i = 0; i < pt.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            largest = std::max(largest, std::abs(pt[i].mean[c]));
            const double a = std::hypot(pt[i].standardError[c], ris[i].standardError[c]);
            const double b = std::hypot(pt[i].standardError[c], restir[i].standardError[c]);
            if (a > 0.0) risVsPT.add(ris[i].mean[c], a, pt[i].mean[c]);
            if (b > 0.0) restirVsPT.add(restir[i].mean[c], b, pt[i].mean[c]);
        }
    EXPECT_GT(largest, 0.1);
    EXPECT_LT(risVsPT.maxAbsZ, 5.0);
    EXPECT_LT(restirVsPT.maxAbsZ, 5.0);
    EXPECT_LT(risVsPT.meanZ2(), 1.6);
    EXPECT_LT(restirVsPT.meanZ2(), 1.6);
}

// The same cube as 8 welded vertices and as 24 (one copy per face, as flat-shaded exports have):
// the silhouette derivative must be identical (Mitsuba 3's projective integrator doubles it).
TEST(Boundary, UnweldedCubeGivesTheSameDerivativeAsWelded) {
    TempDir dir;
    const float c[8][3] = {{-0.5f, -0.5f, -0.5f}, {0.5f, -0.5f, -0.5f}, {-0.5f, 0.5f, -0.5f}, {0.5f, 0.5f, -0.5f},
                           {-0.5f, -0.5f, 0.5f},  {0.5f, -0.5f, 0.5f},  {-0.5f, 0.5f, 0.5f},  {0.5f, 0.5f, 0.5f}};
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    std::ofstream welded(dir.path() / "welded.obj"), split(dir.path() / "split.obj");
    for (const auto& v : c) welded << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
    int next = 1;
    for (const auto& f : faces) {
        welded << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\nf " << f[0] + 1 << " " << f[2] + 1 << " "
               << f[3] + 1 << "\n";
        for (int i = 0; i < 4; ++i) split << "v " << c[f[i]][0] << " " << c[f[i]][1] << " " << c[f[i]][2] << "\n";
        split << "f " << next << " " << next + 1 << " " << next + 2 << "\nf " << next << " " << next + 2 << " "
              << next + 3 << "\n";
        next += 4;
    }
    welded.close();
    split.close();
    auto derivative = [&](const char* file) {
        const json scene = {
            {"camera", camera()},
            {"shapes",
             {{{"name", "background"}, {"type", "rectangle"}, {"size", {6, 6}}, {"emitter", {{"radiance", 1.0}}}},
              {{"name", "cube"},
               {"type", "mesh"},
               {"file", file},
               {"emitter", {{"radiance", 3.0}}},
               {"transform",
                {{"translate", {0.1, 0.0, 1.0}}, {"rotate", {{"axis", {1, 1, 0}}, {"angle_deg", 30}}}}}}}}};
        const auto s =
            std::make_unique<DifferentiableScene>(loadScene(dir.write(std::string(file) + ".json", scene.dump())),
                                                  std::vector<std::string>{"cube.translate"});
        GradientOptions o;
        o.method = Method::PT;
        o.spp = 4;
        o.showProgress = false;
        o.terms = kAll;
        return GradientRenderer(*s).derivativeImage(s->parameters().scalarIndex("cube.translate.x"), o).image;
    };
    const Image a = derivative("welded.obj"), b = derivative("split.obj");
    double total = 0.0;
    for (size_t i = 0; i < a.pixelCount(); ++i) {
        EXPECT_EQ(a[i], b[i]) << i;
        total += std::abs(a[i].x);
    }
    EXPECT_GT(total, 1.0);
}

}  // namespace
}  // namespace psdr::test
