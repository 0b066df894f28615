// Mitsuba 3 XML scenes: the Cornell box of the Mitsuba data set (RGB and spectral) loads with the
// expected camera, shapes and emitter and renders like the same scene written in our JSON; the XML
// machinery (<default>, $name, <include>, transforms, fov axes, shapes, emitters) and its errors.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <functional>

#include <psdr/core/error.h>
#include <psdr/core/io/mitsuba_spectrum.h>
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

constexpr int kFilm = 96;  // the cbox renders: 96² keeps the light region ~20 pixels wide

std::filesystem::path cbox(const std::string& file) { return assetData("scenes/cbox_mitsuba3/" + file); }

// A wrapper that sets the film size before including a scene (the first <default> wins).
std::filesystem::path downscaled(const TempDir& dir, const std::filesystem::path& scene, int res) {
    return dir.write("wrapper.xml", "<scene version=\"3.0.0\">\n  <default name=\"res\" value=\"" +
                                        std::to_string(res) + "\"/>\n  <include filename=\"" + scene.string() +
                                        "\"/>\n</scene>\n");
}

Scene loadXml(const TempDir& dir, const std::string& body, const std::string& name = "scene.xml") {
    return loadScene(dir.write(name, "<scene version=\"3.0.0\">\n" + body + "</scene>\n"));
}

// A minimal scene around `body` (a sensor and a light, so finalize() accepts it).
const char* const kSensorAndLight = R"(  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
)";

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

std::string expectError(const std::function<void()>& load) {
    try {
        load();
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a psdr::Error";
    return "";
}

void expectNear(const Vec3& a, const Vec3& b, float tolerance) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tolerance) << "component " << c;
}

// ---- the Cornell box ------------------------------------------------------------------------

const Color kRgbRadiance(18.387f, 10.9873f, 2.75357f);
// The CIE integral of cbox.xml's "400:0, 500:8, 600:15.6, 700:18.4" (computed independently with
// the same colour-matching fit, 0.1 nm steps).
const Color kSpectralRadiance(20.642f, 10.8937f, 2.7649f);

void expectCboxCamera(const Scene& scene, int res) {
    ASSERT_EQ(scene.cameras.size(), 1u);
    const Camera& camera = scene.cameras[0];
    EXPECT_EQ(camera.width(), res);
    EXPECT_EQ(camera.height(), res);
    expectNear(camera.eye(), Vec3(278, 273, -800), 1e-3f);
    expectNear(camera.forward(), Vec3(0, 0, 1), 1e-6f);
    // Square film: the "smaller" axis is x, and x and y fields of view are equal.
    EXPECT_NEAR(camera.fovYDegrees(), 39.3077f, 1e-4f);
    // Mitsuba's film x runs along −(up × dir) = −x: the red wall (x ≈ 550) is on the image left.
    expectNear(camera.right(), Vec3(-1, 0, 0), 1e-6f);
    const auto red = camera.project(Vec3(550, 274, 280)), green = camera.project(Vec3(5, 274, 280));
    ASSERT_TRUE(red && green);
    EXPECT_LT(red->x, res * 0.2f);
    EXPECT_GT(green->x, res * 0.8f);
}

void expectCboxShapes(const Scene& scene) {
    ASSERT_EQ(scene.shapes.size(), 8u);
    for (const char* name : {"cbox_luminaire", "cbox_floor", "cbox_ceiling", "cbox_back", "cbox_greenwall",
                             "cbox_redwall", "cbox_smallbox", "cbox_largebox"})
        EXPECT_GE(scene.findShape(name), 0) << name;
    const Shape& light = scene.shapes[size_t(scene.findShape("cbox_luminaire"))];
    // The quad at y = 548.8, translated by y −0.5, facing down.
    for (const Vec3& p : light.mesh.positions) EXPECT_NEAR(p.y, 548.3f, 1e-3f);
    EXPECT_LT(light.mesh.areaNormal(0).y, 0.0f);
    EXPECT_EQ(light.mesh.transform.translate, Vec3(0, -0.5f, 0));
    ASSERT_EQ(scene.emitters.size(), 1u);
    EXPECT_EQ(scene.emitters[0].mesh, scene.findShape("cbox_luminaire"));
    EXPECT_EQ(light.emitter, 0);
    EXPECT_EQ(scene.materials[size_t(light.material)].name, "light");
}

Color albedo(const Scene& scene, const std::string& material) {
    const int m = scene.findMaterial(material);
    EXPECT_GE(m, 0) << material;
    return m < 0 ? Color(0.0f) : scene.materials[size_t(m)].albedo.constant();
}

TEST(CornellBox, RgbLoadsCameraShapesAndEmitter) {
    testing::internal::CaptureStderr();
    const Scene scene = loadScene(cbox("cbox-rgb.xml"));
    const std::string warnings = testing::internal::GetCapturedStderr();
    expectCboxCamera(scene, 256);
    expectCboxShapes(scene);
    EXPECT_EQ(scene.emitters[0].radiance, kRgbRadiance);
    EXPECT_EQ(albedo(scene, "red"), Color(0.570068f, 0.0430135f, 0.0443706f));
    EXPECT_EQ(albedo(scene, "box"), Color(0.45f, 0.30f, 0.90f));
    // The integrator and sampler cannot be honoured: one warning line each, naming file and line.
    EXPECT_TRUE(contains(warnings, "fragments/base.xml:7: warning: <integrator type=\"path\"> ignored"));
    EXPECT_TRUE(contains(warnings, "fragments/base.xml:22: warning: <sampler type=\"independent\"> ignored"));
    EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 2);
}

TEST(CornellBox, SpectralLoadsWithReflectancesCloseToMitsubasRgb) {
    testing::internal::CaptureStderr();
    const Scene scene = loadScene(cbox("cbox.xml"));
    testing::internal::GetCapturedStderr();
    expectCboxCamera(scene, 256);
    expectCboxShapes(scene);
    // cbox-rgb.xml's reflectances are Mitsuba's own RGB reductions of these spectra: ours agree
    // to 0.004 (the fit's error; measured worst: red's R, 0.5663 against 0.5701).
    expectNear(albedo(scene, "white"), Color(0.885809f, 0.698859f, 0.666422f), 0.004f);
    expectNear(albedo(scene, "red"), Color(0.570068f, 0.0430135f, 0.0443706f), 0.004f);
    expectNear(albedo(scene, "green"), Color(0.105421f, 0.37798f, 0.076425f), 0.004f);
    expectNear(albedo(scene, "light"), Color(0.936461f, 0.740433f, 0.705267f), 0.004f);
    // The luminaire: the CIE integral of its spectrum. cbox-rgb.xml's radiance agrees in G and B
    // (1%) but its R is 11% lower: that file's RGB was not derived by this integral.
    const Color L = scene.emitters[0].radiance;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(L[c], kSpectralRadiance[c], 2e-3f * kSpectralRadiance[c]);
    EXPECT_NEAR(L.y / kRgbRadiance.y, 1.0f, 0.01f);
    EXPECT_NEAR(L.z / kRgbRadiance.z, 1.0f, 0.01f);
    EXPECT_NEAR(L.x / kRgbRadiance.x, 1.12f, 0.01f);
}

// Region statistics over K independent renders: mean and standard error per channel, regions
// being the pixels whose centre sees a given shape.
struct Region {
    std::vector<std::string> shapes;
    std::vector<size_t> pixels;
    Color mean{0.0f}, standardError{0.0f};
};

std::vector<Region> cboxRegions(const LoadedScene& s) {
    std::vector<Region> regions;
    for (std::vector<std::string> shapes : std::vector<std::vector<std::string>>{{"cbox_redwall"},
                                                                                 {"cbox_greenwall"},
                                                                                 {"cbox_back"},
                                                                                 {"cbox_floor"},
                                                                                 {"cbox_smallbox", "cbox_largebox"},
                                                                                 {"cbox_luminaire"}})
        regions.push_back(Region{std::move(shapes), {}, Color(0.0f), Color(0.0f)});
    const Camera& camera = s.scene.cameras[0];
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            const auto hit = s.tracer->intersect({camera.eye(), camera.direction(x + 0.5f, y + 0.5f)});
            if (!hit) continue;
            const std::string& name = s.scene.shapes[s.scene.locate(hit->triangle).shape].name;
            for (Region& r : regions)
                if (std::find(r.shapes.begin(), r.shapes.end(), name) != r.shapes.end())
                    r.pixels.push_back(size_t(y) * size_t(camera.width()) + size_t(x));
        }
    return regions;
}

std::vector<Region> renderRegions(const LoadedScene& s, int renders, int spp, uint64_t seed) {
    std::vector<Region> regions = cboxRegions(s);
    std::vector<std::vector<Color>> perRender(regions.size());
    for (int k = 0; k < renders; ++k) {
        RenderOptions options;
        options.spp = spp;
        options.seed = seed + uint64_t(k);
        options.showProgress = false;
        const Image image = s.renderer().render(options).image;
        for (size_t r = 0; r < regions.size(); ++r) {
            glm::dvec3 sum(0.0);
            for (size_t p : regions[r].pixels) sum += glm::dvec3(image[p]);
            perRender[r].push_back(Color(sum / double(std::max<size_t>(1, regions[r].pixels.size()))));
        }
    }
    for (size_t r = 0; r < regions.size(); ++r) {
        glm::dvec3 mean(0.0), sq(0.0);
        for (const Color& m : perRender[r]) mean += glm::dvec3(m);
        mean /= double(renders);
        for (const Color& m : perRender[r]) sq += (glm::dvec3(m) - mean) * (glm::dvec3(m) - mean);
        regions[r].mean = Color(mean);
        regions[r].standardError = Color(glm::sqrt(sq / double(renders - 1) / double(renders)));
    }
    return regions;
}

std::unique_ptr<LoadedScene> loadDownscaled(const std::filesystem::path& xml, const TempDir& dir) {
    testing::internal::CaptureStderr();
    auto s = loadSceneFile(downscaled(dir, xml, kFilm));
    testing::internal::GetCapturedStderr();
    return s;
}

std::unique_ptr<LoadedScene> loadJsonReference() {
    auto s = loadSceneFile(projectData("scenes/cbox_json/cbox.json"));
    const Camera& c = s->scene.cameras[0];
    s->scene.cameras[0] = Camera(c.eye(), c.eye() + c.forward(), c.up(), c.fovYDegrees(), kFilm, kFilm);
    return s;
}

// The same scene through both loaders, rendered with independent seeds: region means must agree
// within the noise, |z| < 4 with z = Δ / sqrt(se₁² + se₂²) (18 comparisons: a false alarm has
// probability < 1e-3), and within 3% (the noise at this sample count is ~0.5%).
TEST(CornellBox, RgbXmlRendersLikeTheJsonReference) {
    TempDir dir;
    const auto xml = loadDownscaled(cbox("cbox-rgb.xml"), dir);
    const auto json = loadJsonReference();
    EXPECT_EQ(xml->scene.cameras[0].width(), kFilm);  // the wrapper's <default> won over base.xml's
    const std::vector<Region> a = renderRegions(*xml, 8, 8, 1), b = renderRegions(*json, 8, 8, 101);
    ASSERT_EQ(a.size(), b.size());
    for (size_t r = 0; r < a.size(); ++r) {
        SCOPED_TRACE(a[r].shapes[0]);
        EXPECT_GT(a[r].pixels.size(), 20u);
        EXPECT_EQ(a[r].pixels, b[r].pixels);  // same geometry seen through the same camera
        for (int c = 0; c < 3; ++c) {
            const double se = std::hypot(a[r].standardError[c], b[r].standardError[c]) + 1e-6 * b[r].mean[c];
            EXPECT_LT(std::abs(a[r].mean[c] - b[r].mean[c]) / se, 4.0) << "channel " << c;
            EXPECT_NEAR(a[r].mean[c], b[r].mean[c], 0.03 * b[r].mean[c] + 1e-4) << "channel " << c;
        }
    }
    // The walls have their colours (red left, green right) and the light its radiance.
    EXPECT_GT(a[0].mean.x, 5.0f * a[0].mean.y);
    EXPECT_GT(a[1].mean.y, 1.5f * a[1].mean.x);
    EXPECT_NEAR(a[5].mean.x, kRgbRadiance.x, 0.1f * kRgbRadiance.x);  // edge pixels are partly dark
}

// Direct light on a wall is albedo × radiance × geometry per channel, so the spectral scene's walls
// relate to the RGB scene's by (albedo ratio) × (radiance ratio). Raw, the colours agree to 15%:
// the luminaire's R differs by 12% and the red wall's small G and B albedos by up to 3.5% (0.0015
// absolute; see SpectralLoadsWithReflectancesCloseToMitsubasRgb). With both ratios divided out
// they agree to 1.5% (the noise of two renders that share seeds).
TEST(CornellBox, SpectralWallsMatchRgbWalls) {
    TempDir dir;
    const auto rgb = loadDownscaled(cbox("cbox-rgb.xml"), dir);
    const auto spectral = loadDownscaled(cbox("cbox.xml"), dir);
    const std::vector<Region> a = renderRegions(*rgb, 4, 8, 1), b = renderRegions(*spectral, 4, 8, 1);
    const Color La = rgb->scene.emitters[0].radiance, Lb = spectral->scene.emitters[0].radiance;
    const char* materials[4] = {"red", "green", "white", "white"};
    for (size_t r = 0; r < 4; ++r) {  // red, green, back wall, floor
        SCOPED_TRACE(a[r].shapes[0]);
        const Color ratio = albedo(spectral->scene, materials[r]) / albedo(rgb->scene, materials[r]) * (Lb / La);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(b[r].mean[c] / a[r].mean[c], 1.0, 0.15) << "channel " << c;
            EXPECT_NEAR(b[r].mean[c] / a[r].mean[c] / ratio[c], 1.0, 0.015) << "channel " << c;
        }
    }
}

// ---- spectra ----------------------------------------------------------------------------------

TEST(Spectrum, FitFollowsTheCieTableAndIsNormalisedToY) {
    struct Entry {
        float wavelength;
        Vec3 xyz;
    };
    // CIE 1931 2° table values.
    const Entry table[] = {{450, {0.3362f, 0.0380f, 1.7721f}},
                           {500, {0.0049f, 0.3230f, 0.2720f}},
                           {550, {0.4334f, 0.9950f, 0.0087f}},
                           {600, {1.0622f, 0.6310f, 0.0008f}},
                           {650, {0.2835f, 0.1070f, 0.0000f}}};
    for (const Entry& e : table) expectNear(mitsuba::cieXyz(e.wavelength), e.xyz, 0.01f);
    // A constant spectrum of 1 (illuminant E): Y = 1, and X, Z within 0.2% of it, so linear sRGB
    // is the matrix applied to (1, 1, 1).
    const Color e = mitsuba::spectrumToLinearSrgb({{360, 1}, {830, 1}});
    expectNear(e, mitsuba::xyzToLinearSrgb(Vec3(1.0f)), 0.006f);
    // Zero outside the listed range, linear in between: a 400–700 nm box of 2 loses under 1% of
    // the colour-matching integrals, and a ramp is the mean of its ends.
    const Color box = mitsuba::spectrumToLinearSrgb({{400, 2}, {700, 2}});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(box[c], 2.0f * e[c], 0.01f * 2.0f * e[c]);
    const Color ramp = mitsuba::spectrumToLinearSrgb({{360, 0}, {830, 4}});
    const Color halfway = mitsuba::spectrumToLinearSrgb({{360, 2}, {595, 2}, {830, 2}});
    EXPECT_GT(ramp.x, halfway.x);  // the ramp is red-heavy
    EXPECT_LT(ramp.z, halfway.z);
    EXPECT_EQ(mitsuba::spectrumToLinearSrgb({{300, 5}, {350, 5}}), Color(0.0f));  // outside 360–830 nm
}

// ---- the XML machinery ------------------------------------------------------------------------

TEST(MitsubaXml, DefaultsSubstituteAndIncludesNest) {
    TempDir dir;
    std::filesystem::create_directories(dir.path() / "parts");
    dir.write("parts/shapes.xml", R"(<scene version="3.0.0">
  <default name="albedo" value="0.9"/>
  <bsdf type="diffuse" id="paint"><rgb name="reflectance" value="$albedo"/></bsdf>
  <include filename="more.xml"/>
</scene>
)");
    dir.write("parts/more.xml", R"(<scene version="3.0.0">
  <shape type="$kind" id="panel_$kind"><ref id="paint"/></shape>
</scene>
)");
    const Scene scene = loadXml(dir, R"(  <default name="w" value="40"/>
  <default name="kind" value="rectangle"/>
  <default name="albedo" value="0.25, 0.5, 0.75"/>
  <default name="w" value="99"/>
  <include filename="parts/shapes.xml"/>
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="$w"/><integer name="height" value="$w"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
)");
    EXPECT_EQ(scene.cameras[0].width(), 40);  // the first <default> wins
    ASSERT_EQ(scene.shapes.size(), 1u);
    EXPECT_EQ(scene.shapes[0].name, "panel_rectangle");
    EXPECT_EQ(albedo(scene, "paint"), Color(0.25f, 0.5f, 0.75f));
}

TEST(MitsubaXml, TransformsComposeInDocumentOrder) {
    TempDir dir;
    const Scene scene = loadXml(dir, std::string(kSensorAndLight) + R"(  <shape type="rectangle">
    <transform name="to_world"><translate x="1"/><rotate y="1" angle="90"/><scale value="2"/></transform>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/></transform>
  </shape>
)");
    // M = S·R·T: (1,1,0) → (2,1,0) → rotated 90° about y (x → −z) → (0,1,−2) → (0,2,−4).
    const TriangleMesh& a = scene.shapes[0].mesh;
    expectNear(a.positions[2], Vec3(0, 2, -4), 1e-5f);
    // Decomposed into translate/rotate/scale, so the shape's .translate/.rotate are parameters.
    EXPECT_FALSE(a.transform.matrix.has_value());
    expectNear(scene.shapes[1].mesh.positions[2], Vec3(6, 7, 7), 1e-5f);  // row-major
    EXPECT_EQ(scene.shapes[1].mesh.transform.translate, Vec3(5, 6, 7));
}

float loadedFovY(const TempDir& dir, const std::string& axis, int width, int height) {
    return loadXml(dir, R"(  <sensor type="perspective">
    <float name="fov" value="60"/><string name="fov_axis" value=")" +
                            axis + R"("/>
    <film type="hdrfilm"><integer name="width" value=")" +
                            std::to_string(width) + R"("/><integer name="height" value=")" + std::to_string(height) +
                            R"("/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
)")
        .cameras[0]
        .fovYDegrees();
}

TEST(MitsubaXml, FovAxesConvertToVerticalFov) {
    TempDir dir;
    const float t = std::tan(glm::radians(30.0f));
    auto fovY = [](float tanHalf) { return glm::degrees(2.0f * std::atan(tanHalf)); };
    EXPECT_NEAR(loadedFovY(dir, "x", 80, 40), fovY(t / 2.0f), 1e-4f);
    EXPECT_NEAR(loadedFovY(dir, "y", 80, 40), 60.0f, 1e-4f);
    EXPECT_NEAR(loadedFovY(dir, "diagonal", 80, 40), fovY(t / std::sqrt(5.0f)), 1e-4f);
    EXPECT_NEAR(loadedFovY(dir, "smaller", 80, 40), 60.0f, 1e-4f);
    EXPECT_NEAR(loadedFovY(dir, "larger", 80, 40), fovY(t / 2.0f), 1e-4f);
    EXPECT_NEAR(loadedFovY(dir, "smaller", 40, 80), fovY(t * 2.0f), 1e-4f);
}

TEST(MitsubaXml, ShapesFollowMitsubasConventions) {
    TempDir dir;
    const Scene scene =
        loadXml(dir, std::string(kSensorAndLight) +
                         R"(  <shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>
  <shape type="disk"/>
  <shape type="cube"/>
  <shape type="sphere"><point name="center" x="1" y="2" z="3"/><float name="radius" value="0.5"/></shape>
)");
    ASSERT_EQ(scene.shapes.size(), 4u);
    const TriangleMesh& rectangle = scene.shapes[0].mesh;
    EXPECT_LT(rectangle.areaNormal(0).z, 0.0f);  // flipped from +z
    double area = 0.0;
    for (size_t t = 0; t < rectangle.triangleCount(); ++t) area += rectangle.area(t);
    EXPECT_NEAR(area, 4.0, 1e-6);  // [-1,1]²
    // uv (0,0) (the image's top-left) sits at Mitsuba's corner (−1,−1).
    for (size_t t = 0; t < rectangle.triangleCount(); ++t)
        for (int c = 0; c < 3; ++c) {
            const Vec3 p = rectangle.vertex(t, c);
            expectNear(Vec3(rectangle.cornerUVs[3 * t + c], 0.0f), Vec3(0.5f * (p.x + 1), 0.5f * (p.y + 1), 0.0f),
                       1e-6f);
        }
    for (const Vec3& p : scene.shapes[1].mesh.positions) EXPECT_LE(glm::length(p), 1.0f + 1e-6f);
    for (const Vec3& p : scene.shapes[2].mesh.positions) expectNear(glm::abs(p), Vec3(1.0f), 1e-6f);
    for (const Vec3& p : scene.shapes[3].mesh.positions) EXPECT_NEAR(glm::length(p - Vec3(1, 2, 3)), 0.5f, 1e-5f);
    // Every shape without a BSDF gets Mitsuba's default diffuse 0.5.
    EXPECT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].albedo.constant(), Color(0.5f));
}

TEST(MitsubaXml, EnvironmentEmittersUseMitsubasLatLongFrame) {
    TempDir dir;
    // One bright texel at Mitsuba's (u, v) = (0.3125, 0.375): θ = 0.375π, φ = 0.625π.
    Image sky(8, 4);
    sky(2, 1) = Color(7.0f);
    writeImage(sky, dir.path() / "sky.exr");
    const float theta = 0.375f * kPi, phi = 0.625f * kPi;
    // Mitsuba's direction of (θ, φ): (sinθ sinφ, cosθ, −sinθ cosφ).
    const Vec3 local(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
    auto envmapScene = [&](const std::string& transform) {
        return loadXml(
            dir,
            std::string(kSensorAndLight).substr(0, std::string(kSensorAndLight).find("  <emitter")) +
                R"(  <emitter type="envmap"><string name="filename" value="sky.exr"/><float name="scale" value="2"/>)" +
                transform + "</emitter>\n  <shape type=\"rectangle\"/>\n");
    };
    const Scene plain = envmapScene("");
    EXPECT_EQ(plain.envmap->eval(local), Color(14.0f));
    EXPECT_EQ(plain.envmap->eval(-local), Color(0.0f));
    // Rotated 90° about +y: the texel now lights from R·local = (z, y, −x).
    const Scene turned = envmapScene(R"(<transform name="to_world"><rotate y="1" angle="90"/></transform>)");
    EXPECT_EQ(turned.envmap->eval(Vec3(local.z, local.y, -local.x)), Color(14.0f));
    EXPECT_EQ(turned.envmap->eval(local), Color(0.0f));

    const Scene constant = loadXml(dir, std::string(kSensorAndLight) + "  <shape type=\"cube\"/>\n");
    EXPECT_EQ(constant.envmap->eval(Vec3(0, 1, 0)), Color(1.0f));
    EXPECT_EQ(constant.envmap->eval(glm::normalize(Vec3(1, -2, 3))), Color(1.0f));
}

TEST(MitsubaXml, UnsupportedBsdfsWarnAndApproximate) {
    TempDir dir;
    testing::internal::CaptureStderr();
    const Scene scene = loadXml(dir, std::string(kSensorAndLight) + R"(  <shape type="cube">
    <bsdf type="roughconductor" id="metal"><rgb name="specular_reflectance" value="0.9, 0.6, 0.3"/></bsdf>
  </shape>
  <shape type="cube"><bsdf type="dielectric" id="glass"/></shape>
  <shape type="cube"><bsdf type="twosided"><bsdf type="roughplastic" id="plastic"><spectrum name="diffuse_reflectance" value="0.2"/></bsdf></bsdf></shape>
)");
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_EQ(albedo(scene, "metal"), Color(0.9f, 0.6f, 0.3f));
    EXPECT_EQ(albedo(scene, "glass"), Color(0.5f));
    EXPECT_EQ(albedo(scene, "plastic"), Color(0.2f));
    EXPECT_TRUE(contains(
        warnings,
        "scene.xml:9: warning: <bsdf type=\"roughconductor\"> approximated as diffuse with its specular_reflectance"));
    EXPECT_TRUE(contains(
        warnings, "scene.xml:11: warning: <bsdf type=\"dielectric\"> approximated as grey diffuse (albedo 0.5)"));
    EXPECT_TRUE(contains(
        warnings,
        "scene.xml:12: warning: <bsdf type=\"roughplastic\"> approximated as diffuse with its diffuse_reflectance"));
    EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 3);  // twosided is not approximate
}

TEST(MitsubaXml, ErrorsNameTheFileAndLine) {
    TempDir dir;
    const std::string sensor = kSensorAndLight;  // lines 2-7 of each file below
    auto error = [&](const std::string& body) { return expectError([&] { loadXml(dir, body, "bad.xml"); }); };
    EXPECT_TRUE(contains(error("  <shape type=\"cube\">\n  <shape>\n"), "bad.xml: line 4: malformed XML"));
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"cube\"><bsdf type=\"fancy\"/></shape>\n"),
                         "bad.xml: line 8: BSDF type 'fancy' is not supported"));
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"torus\"/>\n"),
                         "bad.xml: line 8: shape type 'torus' is not supported"));
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"cube\">\n    <flaot name=\"x\" value=\"1\"/>\n  </shape>\n"),
                         "bad.xml: line 9: unknown element <flaot>"));
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"sphere\"><float name=\"radius\" value=\"1.5cm\"/></shape>\n"),
                         "bad.xml: line 8: '1.5cm' is not a finite number"));
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"obj\"><string name=\"filename\" value=\"$mesh\"/></shape>\n"),
                         "bad.xml: line 8: undefined parameter '$mesh'"));
    EXPECT_TRUE(
        contains(error(sensor + "  <shape type=\"obj\"><string name=\"filename\" value=\"missing.obj\"/></shape>\n"),
                 "bad.xml: line 8: file not found: missing.obj"));
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"cube\"><ref id=\"nowhere\"/></shape>\n"),
                         "bad.xml: line 8: reference to unknown id 'nowhere'"));
    // References must not make an object contain itself (found by fuzz_mitsuba_xml as a leak).
    EXPECT_TRUE(contains(error(sensor + "  <bsdf type=\"diffuse\" id=\"a\">\n    <ref id=\"a\"/>\n  </bsdf>\n"),
                         "bad.xml: line 9: reference to id 'a' makes a cycle: the <bsdf type=\"diffuse\"> it names ("));
    EXPECT_TRUE(
        contains(error(sensor + "  <texture type=\"bitmap\" id=\"t\"><ref name=\"x\" id=\"b\"/></texture>\n"
                                "  <bsdf type=\"diffuse\" id=\"b\"><ref name=\"reflectance\" id=\"t\"/></bsdf>\n"),
                 "bad.xml: line 9: reference to id 't' makes a cycle: the <texture type=\"bitmap\"> it names ("));
    EXPECT_TRUE(contains(error(sensor + "  <emitter type=\"point\"/>\n"),
                         "bad.xml: line 8: emitter type 'point' is not supported"));
    // Numbers finite as doubles but not as floats would become infinite (JSON scenes refuse them too).
    EXPECT_TRUE(contains(error(sensor + "  <shape type=\"cube\"><emitter type=\"area\"><rgb name=\"radiance\" "
                                        "value=\"1e39\"/></emitter></shape>\n"),
                         "bad.xml: line 8: '1e39' is out of the float range"));
    // A negative texel in a reflectance texture (EXR allows them).
    Image negative(2, 2, Color(0.5f));
    negative[3] = Color(-1.0f, 0.5f, 0.5f);
    writeImage(negative, dir.path() / "negative.exr");
    EXPECT_TRUE(contains(
        error(sensor + "  <shape type=\"cube\"><bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\">\n"
                       "    <string name=\"filename\" value=\"negative.exr\"/></texture></bsdf></shape>\n"),
        "bad.xml: line 9: negative.exr: pixel (1, 1) is negative (-1"));
    EXPECT_TRUE(contains(expectError([&] { loadScene(dir.write("nover.xml", "<scene>\n</scene>\n")); }),
                         "nover.xml: line 1: <scene> needs the attribute 'version'"));
    dir.write("loop.xml", "<scene version=\"3.0.0\">\n\n  <include filename=\"loop.xml\"/>\n</scene>\n");
    EXPECT_TRUE(
        contains(expectError([&] { loadScene(dir.path() / "loop.xml"); }), "loop.xml: line 3: recursive include"));
}

// Files a scene names must be regular files: /dev/zero or a FIFO as an include or a spectrum
// file is refused at once (they grew without bound or blocked), naming the line and the file.
TEST(MitsubaXml, SpecialFilesAreRefused) {
    TempDir dir;
    const std::filesystem::path fifo = dir.path() / "fifo.xml";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string sensor = kSensorAndLight;  // lines 2-7
    auto error = [&](const std::string& body) { return expectError([&] { loadXml(dir, body, "bad.xml"); }); };
    EXPECT_TRUE(contains(error(sensor + "  <include filename=\"/dev/zero\"/>\n"),
                         "bad.xml: line 8: included file /dev/zero: not a regular file (a character device)"));
    EXPECT_TRUE(contains(error(sensor + "  <include filename=\"fifo.xml\"/>\n"),
                         "bad.xml: line 8: included file " + fifo.string() + ": not a regular file (a FIFO)"));
    for (const std::string& file : {std::string("/dev/zero"), fifo.string()})
        EXPECT_TRUE(contains(
            error(sensor +
                  "  <shape type=\"cube\"><bsdf type=\"diffuse\">\n    <spectrum name=\"reflectance\" filename=\"" +
                  file + "\"/>\n  </bsdf></shape>\n"),
            "bad.xml: line 9: spectrum file " + file + ": not a regular file"));
}

// 10,000 nested elements overflowed the stack; nesting is bounded with an error naming the line.
TEST(MitsubaXml, DeepNestingIsAnError) {
    TempDir dir;
    std::string body = std::string(kSensorAndLight) + "  <shape type=\"cube\">\n";  // line 8
    for (int i = 0; i < 10000; ++i) body += "<bsdf type=\"twosided\">";
    for (int i = 0; i < 10000; ++i) body += "</bsdf>";
    body += "\n  </shape>\n";
    EXPECT_TRUE(contains(expectError([&] { loadXml(dir, body, "deep.xml"); }),
                         "deep.xml: line 9: elements nest more than 100 deep"));
}

}  // namespace
}  // namespace psdr::test
