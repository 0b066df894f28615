// loadGltfScene / readGltfMesh on the Khronos sample assets in data/assets, emissive variants of
// them (a scene needs an emitter), and a small hand-built file for accessor corner cases.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <nlohmann/json.hpp>

#include <psdr/core/error.h>
#include <psdr/core/image.h>
#include <psdr/core/io/gltf_loader.h>
#include <psdr/core/io/mesh_io.h>

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace psdr;

namespace {

const fs::path kGltf = fs::path(PSDR_SOURCE_DIR) / "data/assets/gltf";

class Gltf : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("psdr_gltf_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                std::to_string(getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // A copy of a .gltf asset whose materials all emit (1,1,1), with the files it refers to
    // copied alongside. An asset without materials gets one for every primitive.
    fs::path emissiveCopy(const fs::path& source) const {
        json gltf = json::parse(std::ifstream(source));
        for (const char* kind : {"buffers", "images"})
            for (const json& entry : gltf.value(kind, json::array())) {
                const std::string uri = entry.value("uri", "");
                if (!uri.empty() && uri.rfind("data:", 0) != 0)
                    fs::copy_file(source.parent_path() / uri, dir_ / uri, fs::copy_options::overwrite_existing);
            }
        if (!gltf.contains("materials")) {
            gltf["materials"] = json::array({json::object()});
            for (json& mesh : gltf["meshes"])
                for (json& primitive : mesh["primitives"]) primitive["material"] = 0;
        }
        for (json& material : gltf["materials"]) material["emissiveFactor"] = {1.0, 1.0, 1.0};
        const fs::path path = dir_ / source.filename();
        std::ofstream(path) << gltf.dump();
        return path;
    }

    fs::path dir_;
};

void expectNear(const Vec3& a, const Vec3& b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

void expectNear(const Vec2& a, const Vec2& b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
}

template <typename Load>
void expectError(const fs::path& path, const std::string& problem, Load load) {
    try {
        load(path);
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path.string()), std::string::npos) << message;
        EXPECT_NE(message.find(problem), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

Scene loadScene(const fs::path& path) { return loadGltfScene(path); }

bool containsPoint(const std::vector<Vec3>& points, const Vec3& p, float tolerance = 1e-4f) {
    for (const Vec3& q : points)
        if (glm::length(q - p) < tolerance) return true;
    return false;
}

Color srgb8(int r, int g, int b) {
    return Color(srgbToLinear(r / 255.0f), srgbToLinear(g / 255.0f), srgbToLinear(b / 255.0f));
}

// A GLB's two chunks, to derive variants of the binary sample assets.
struct Glb {
    json gltf;
    std::string bin;
};

Glb readGlb(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto word = [&bytes](size_t offset) {
        uint32_t value;
        std::memcpy(&value, bytes.data() + offset, 4);
        return size_t(value);
    };
    const size_t jsonLength = word(12), binOffset = 20 + jsonLength;
    return {json::parse(bytes.substr(20, jsonLength)), bytes.substr(binOffset + 8, word(binOffset))};
}

void writeGlb(const Glb& glb, const fs::path& path) {
    std::string text = glb.gltf.dump(), bin = glb.bin;
    text.resize((text.size() + 3) / 4 * 4, ' ');
    bin.resize((bin.size() + 3) / 4 * 4, '\0');
    std::string out = "glTF";
    auto word = [&out](size_t value) {
        const uint32_t v = uint32_t(value);
        out.append(reinterpret_cast<const char*>(&v), 4);
    };
    word(2);
    word(12 + 8 + text.size() + 8 + bin.size());
    word(text.size());
    out += "JSON" + text;
    word(bin.size());
    out += std::string("BIN\0", 4) + bin;
    std::ofstream(path, std::ios::binary) << out;
}

// BoxTextured.glb with its material emitting (1,1,1); its texture is a PNG in a bufferView.
Glb emissiveBoxTexturedGlb() {
    Glb glb = readGlb(kGltf / "BoxTextured/glTF-Binary/BoxTextured.glb");
    for (json& material : glb.gltf["materials"]) material["emissiveFactor"] = {1.0, 1.0, 1.0};
    return glb;
}

}  // namespace

TEST_F(Gltf, BoxIsTheSameFromGltfGlbAndEmbedded) {
    const TriangleMesh box = readGltfMesh(kGltf / "Box/glTF/Box.gltf");
    ASSERT_EQ(box.triangleCount(), 12u);
    EXPECT_EQ(box.objectPositions.size(), 8u);  // 24 glTF vertices welded to the cube's 8 corners
    EXPECT_EQ(box.cornerNormals.size(), 36u);
    EXPECT_TRUE(box.cornerUVs.empty());
    // The root node's matrix maps (x, y, z) to (x, z, -y): the first triangle, (-.5,-.5,.5),
    // (.5,-.5,.5), (-.5,.5,.5) with normal +z in the file, lands on the top face.
    const glm::uvec3 t = box.triangles[0];
    expectNear(box.objectPositions[t[0]], Vec3(-0.5f, 0.5f, 0.5f));
    expectNear(box.objectPositions[t[1]], Vec3(0.5f, 0.5f, 0.5f));
    expectNear(box.objectPositions[t[2]], Vec3(-0.5f, 0.5f, -0.5f));
    for (int c = 0; c < 3; ++c) expectNear(box.cornerNormals[c], Vec3(0, 1, 0));

    for (const char* other : {"Box/glTF-Binary/Box.glb", "Box/glTF-Embedded/Box.gltf"}) {
        SCOPED_TRACE(other);
        const TriangleMesh same = readMeshFile(kGltf / other);  // through the generic entry point
        EXPECT_EQ(same.objectPositions, box.objectPositions);
        EXPECT_EQ(same.triangles, box.triangles);
        EXPECT_EQ(same.cornerNormals, box.cornerNormals);
    }
}

TEST_F(Gltf, SceneWithoutEmissionIsRejected) { expectError(kGltf / "Box/glTF/Box.gltf", "no emitter", loadScene); }

TEST_F(Gltf, BoxSceneHasFactorMaterialEmitterAndAutoFramedCamera) {
    const Scene scene = loadGltfScene(emissiveCopy(kGltf / "Box/glTF/Box.gltf"), GltfLoadOptions{64});
    EXPECT_NE(scene.source.find("Box.gltf"), std::string::npos);
    ASSERT_EQ(scene.shapes.size(), 1u);
    EXPECT_EQ(scene.shapes[0].name, "Mesh_0");
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].name, "material0");
    ASSERT_TRUE(scene.materials[0].albedo.isConstant());
    expectNear(scene.materials[0].albedo.constant(), Color(0.8f, 0.0f, 0.0f));
    EXPECT_EQ(scene.shapes[0].material, 0);
    ASSERT_EQ(scene.emitters.size(), 1u);
    EXPECT_EQ(scene.shapes[0].emitter, 0);
    EXPECT_EQ(scene.emitters[0].mesh, 0);
    EXPECT_EQ(scene.emitters[0].exponent, 0.0f);
    expectNear(scene.emitters[0].radiance, Color(1.0f));

    // No camera in the file: the bounding sphere (radius √3/2) seen from +z with a 40° view.
    ASSERT_EQ(scene.cameras.size(), 1u);
    const Camera& camera = scene.cameras[0];
    EXPECT_EQ(camera.width(), 64);
    EXPECT_EQ(camera.height(), 64);
    expectNear(camera.eye(), Vec3(0.0f, 0.0f, 0.5f * std::sqrt(3.0f) / std::sin(glm::radians(20.0f))));
    expectNear(camera.forward(), Vec3(0, 0, -1));
    for (const Vec3& p : scene.shapes[0].mesh.positions) {
        const auto film = camera.project(p);
        ASSERT_TRUE(film.has_value());
        EXPECT_GT(film->x, 0.0f);
        EXPECT_LT(film->x, 64.0f);
        EXPECT_GT(film->y, 0.0f);
        EXPECT_LT(film->y, 64.0f);
    }
}

TEST_F(Gltf, BoxTexturedDecodesTheBaseColorTexture) {
    const Scene scene = loadGltfScene(emissiveCopy(kGltf / "BoxTextured/glTF/BoxTextured.gltf"));
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].name, "Texture");
    const std::shared_ptr<Image>& image = scene.materials[0].albedo.image();
    ASSERT_TRUE(image);
    EXPECT_EQ(image->width(), 211);
    EXPECT_EQ(image->height(), 211);
    // Palette PNG: texel (50, 30) is the logo's blue (108, 173, 223), (0, 0) the grey border.
    expectNear((*image)(50, 30), srgb8(108, 173, 223));
    expectNear((*image)(0, 0), srgb8(220, 220, 220));
    const TriangleMesh& mesh = scene.shapes[0].mesh;
    ASSERT_EQ(mesh.cornerUVs.size(), 36u);
    for (const Vec2& uv : mesh.cornerUVs) {
        EXPECT_GE(uv.x, 0.0f);
        EXPECT_LE(uv.x, 6.0f);
        EXPECT_GE(uv.y, 0.0f);
        EXPECT_LE(uv.y, 1.0f);
    }
    for (const char* other :
         {"BoxTextured/glTF-Binary/BoxTextured.glb", "BoxTextured/glTF-Embedded/BoxTextured.gltf"}) {
        SCOPED_TRACE(other);
        const TriangleMesh same = readGltfMesh(kGltf / other);
        EXPECT_EQ(same.triangles, mesh.triangles);
        EXPECT_EQ(same.cornerUVs, mesh.cornerUVs);
    }
}

// OpenImageIO decodes the texture from its bufferView (GLB), data: uri (embedded) or file to the
// texels readImage gives for the PNG file.
TEST_F(Gltf, BoxTexturedImagesDecodeAsTheirPngFile) {
    const Image png = readImage(kGltf / "BoxTextured/glTF/CesiumLogoFlat.png");
    writeGlb(emissiveBoxTexturedGlb(), dir_ / "box.glb");
    auto texels = [](const fs::path& file) {
        const std::shared_ptr<Image> image = loadGltfScene(file).materials.at(0).albedo.image();
        return image ? image->pixels() : std::vector<Color>();
    };
    EXPECT_EQ(texels(dir_ / "box.glb"), png.pixels());
    EXPECT_EQ(texels(emissiveCopy(kGltf / "BoxTextured/glTF-Embedded/BoxTextured.gltf")), png.pixels());
    EXPECT_EQ(texels(emissiveCopy(kGltf / "BoxTextured/glTF/BoxTextured.gltf")), png.pixels());

    // A JPEG image file: the same texels up to the compression error.
    writeImage(png, dir_ / "logo.jpg");
    const fs::path gltf = emissiveCopy(kGltf / "BoxTextured/glTF/BoxTextured.gltf");
    json patched = json::parse(std::ifstream(gltf));
    patched["images"][0]["uri"] = "logo.jpg";
    std::ofstream(gltf) << patched.dump();
    const std::vector<Color> jpeg = texels(gltf);
    ASSERT_EQ(jpeg.size(), png.pixelCount());
    EXPECT_LT(glm::length(jpeg[50 + 30 * 211] - png(50, 30)), 0.05f);
}

TEST_F(Gltf, DuckHasItsCamera) {
    EXPECT_EQ(readGltfMesh(kGltf / "Duck/glTF-Binary/Duck.glb").triangleCount(), 4212u);
    const Scene scene = loadGltfScene(emissiveCopy(kGltf / "Duck/glTF/Duck.gltf"), GltfLoadOptions{256});
    ASSERT_EQ(scene.shapes.size(), 1u);
    EXPECT_EQ(scene.shapes[0].name, "LOD3spShape_0");
    EXPECT_EQ(scene.shapes[0].mesh.triangleCount(), 4212u);
    EXPECT_EQ(scene.materials[0].name, "blinn3-fx");
    ASSERT_TRUE(scene.materials[0].albedo.image());
    EXPECT_EQ(scene.materials[0].albedo.image()->width(), 512);

    ASSERT_EQ(scene.cameras.size(), 1u);
    const Camera& camera = scene.cameras[0];
    EXPECT_NEAR(camera.fovYDegrees(), glm::degrees(0.6605925559997559), 1e-4);
    EXPECT_EQ(camera.height(), 256);
    EXPECT_EQ(camera.width(), 384);  // aspectRatio 1.5
    // The camera node sits under the root's 0.01 scale; its third matrix column is local +Z.
    expectNear(camera.eye(), 0.01f * Vec3(400.113f, 463.264f, -431.078f), 1e-4f);
    expectNear(camera.forward(), -glm::normalize(Vec3(0.536475f, 0.621148f, -0.571288f)), 1e-4f);
    const auto centre = camera.project(scene.bounds().centre());
    ASSERT_TRUE(centre.has_value());
    EXPECT_NEAR(centre->x, 192.0f, 60.0f);
    EXPECT_NEAR(centre->y, 128.0f, 60.0f);
}

TEST_F(Gltf, CamerasPicksThePerspectiveCamera) {
    // glTF/ has no "scene" property (an older export); glTF-Embedded has one.
    for (const char* file : {"Cameras/glTF/Cameras.gltf", "Cameras/glTF-Embedded/Cameras.gltf"}) {
        SCOPED_TRACE(file);
        const Scene scene = loadGltfScene(emissiveCopy(kGltf / file), GltfLoadOptions{100});
        ASSERT_EQ(scene.cameras.size(), 1u);
        const Camera& camera = scene.cameras[0];
        expectNear(camera.eye(), Vec3(0.5f, 0.5f, 3.0f));
        expectNear(camera.forward(), Vec3(0, 0, -1));
        expectNear(camera.up(), Vec3(0, 1, 0));
        EXPECT_NEAR(camera.fovYDegrees(), glm::degrees(0.7), 1e-4);
        EXPECT_EQ(camera.width(), 100);
        EXPECT_EQ(camera.height(), 100);
        // The quad's node rotates it by about -45° around x: (0, 1, 0) goes to (0, .707, -.707).
        ASSERT_EQ(scene.shapes.size(), 1u);
        EXPECT_EQ(scene.shapes[0].mesh.triangleCount(), 2u);
        EXPECT_TRUE(containsPoint(scene.shapes[0].mesh.positions, Vec3(0.0f, 0.70711f, -0.70711f), 2e-3f));
    }
}

TEST_F(Gltf, MultiUVTestEmitsTheMeanOfItsEmissiveTexture) {
    const fs::path dir = kGltf / "MultiUVTest/glTF";
    const Scene scene = loadGltfScene(dir / "MultiUVTest.gltf", GltfLoadOptions{256});
    ASSERT_EQ(scene.emitters.size(), 1u);
    ASSERT_EQ(scene.shapes.size(), 1u);
    EXPECT_EQ(scene.shapes[0].name, "Cube_0");
    EXPECT_EQ(scene.shapes[0].emitter, 0);
    EXPECT_EQ(scene.emitters[0].mesh, 0);
    // emissiveFactor (1,1,1) × mean of uv1.png (decoded independently through OpenImageIO).
    expectNear(scene.emitters[0].radiance, readImage(dir / "uv1.png").mean(), 1e-4f);
    EXPECT_GT(average(scene.emitters[0].radiance), 0.0f);
    // The base colour reads TEXCOORD_0 (u up to 0.75), not the emissive texture's TEXCOORD_1 (≤ 0.25).
    float maxU = 0.0f;
    for (const Vec2& uv : scene.shapes[0].mesh.cornerUVs) maxU = std::max(maxU, uv.x);
    EXPECT_NEAR(maxU, 0.74996f, 1e-4f);
    EXPECT_EQ(scene.materials[0].albedo.image()->width(), 1024);
    ASSERT_EQ(scene.cameras.size(), 1u);
    EXPECT_EQ(scene.cameras[0].width(), 455);  // round(256 × 16/9)
    EXPECT_NEAR(scene.cameras[0].fovYDegrees(), glm::degrees(0.5033799372418416), 1e-4);
}

// A quad with interleaved float positions and normalised ushort uvs (byteStride 16), u8 indices,
// mirrored by its node; a POINTS primitive that must be skipped; an unindexed triangle without
// material; emissive strength from KHR_materials_emissive_strength.
TEST_F(Gltf, AccessorLayoutsModesAndMirroring) {
    std::string bin;
    auto append = [&bin](const void* data, size_t size) { bin.append(static_cast<const char*>(data), size); };
    const float positions[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const uint16_t uvs[4][2] = {{0, 0}, {65535, 0}, {65535, 65535}, {0, 65535}};
    for (int v = 0; v < 4; ++v) {
        append(positions[v], 12);
        append(uvs[v], 4);
    }
    const uint8_t indices[8] = {0, 1, 2, 0, 2, 3, 0, 0};
    append(indices, 8);

    auto write = [&](int lastIndex) {
        json gltf = {{"asset", {{"version", "2.0"}}},
                     {"extensionsUsed", {"KHR_materials_emissive_strength"}},
                     {"scene", 0},
                     {"scenes", {{{"nodes", {0}}}}},
                     {"nodes", {{{"mesh", 0}, {"scale", {-1.0, 1.0, 1.0}}, {"translation", {0.0, 0.0, -2.0}}}}},
                     {"meshes",
                      {{{"name", "quad"},
                        {"primitives",
                         {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}},
                          {{"attributes", {{"POSITION", 0}}}, {"mode", 0}},
                          {{"attributes", {{"POSITION", 3}}}}}}}}},
                     {"materials",
                      {{{"name", "glow"},
                        {"emissiveFactor", {2.0, 1.0, 0.5}},
                        {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 3.0}}}}}}}},
                     {"buffers", {{{"uri", "quad.bin"}, {"byteLength", bin.size()}}}},
                     {"bufferViews",
                      {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 64}, {"byteStride", 16}},
                       {{"buffer", 0}, {"byteOffset", 64}, {"byteLength", 6}}}},
                     {"accessors",
                      {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                       {{"bufferView", 0},
                        {"byteOffset", 12},
                        {"componentType", 5123},
                        {"normalized", true},
                        {"count", 4},
                        {"type", "VEC2"}},
                       {{"bufferView", 1}, {"componentType", 5121}, {"count", 6}, {"type", "SCALAR"}},
                       {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}}};
        bin[64 + 5] = char(lastIndex);
        std::ofstream(dir_ / "quad.bin", std::ios::binary) << bin;
        const fs::path path = dir_ / "quad.gltf";
        std::ofstream(path) << gltf.dump();
        return path;
    };

    const Scene scene = loadGltfScene(write(3));
    ASSERT_EQ(scene.shapes.size(), 2u);  // the POINTS primitive is skipped
    EXPECT_EQ(scene.shapes[0].name, "quad_0");
    EXPECT_EQ(scene.shapes[1].name, "quad_2");
    const TriangleMesh& quad = scene.shapes[0].mesh;
    ASSERT_EQ(quad.triangleCount(), 2u);
    // Mirrored in x and moved to z = -2, and the winding swapped so the front still faces +z.
    expectNear(quad.vertex(0, 0), Vec3(0, 0, -2));
    expectNear(quad.vertex(0, 1), Vec3(-1, 1, -2));
    expectNear(quad.vertex(0, 2), Vec3(-1, 0, -2));
    EXPECT_GT(glm::dot(quad.areaNormal(0), Vec3(0, 0, 1)), 0.0f);
    EXPECT_GT(glm::dot(quad.areaNormal(1), Vec3(0, 0, 1)), 0.0f);
    // Normalised ushort uvs follow their corners through the swap.
    expectNear(quad.cornerUVs[0], Vec2(0, 0));
    expectNear(quad.cornerUVs[1], Vec2(1, 1));
    expectNear(quad.cornerUVs[2], Vec2(1, 0));

    ASSERT_EQ(scene.emitters.size(), 1u);
    expectNear(scene.emitters[0].radiance, Color(6.0f, 3.0f, 1.5f));
    EXPECT_EQ(scene.emitters[0].mesh, 0);
    // The unindexed triangle has no material: the default grey.
    EXPECT_EQ(scene.shapes[1].mesh.triangleCount(), 1u);
    ASSERT_GE(scene.shapes[1].material, 0);
    EXPECT_EQ(scene.materials[scene.shapes[1].material].name, "default");
    expectNear(scene.materials[scene.shapes[1].material].albedo.constant(), Color(0.8f));
    EXPECT_EQ(scene.shapes[1].emitter, -1);

    expectError(write(7), "out of range", loadScene);
    expectError(dir_ / "quad.gltf", "out of range", readGltfMesh);
}

TEST_F(Gltf, BadFilesNameTheFile) {
    expectError(dir_ / "missing.gltf", "not found", loadScene);
    expectError(dir_ / "missing.glb", "not found", readGltfMesh);

    std::ifstream in(kGltf / "Box/glTF-Binary/Box.glb", std::ios::binary);
    const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const fs::path truncated = dir_ / "truncated.glb";
    std::ofstream(truncated, std::ios::binary) << glb.substr(0, glb.size() / 2);
    expectError(truncated, "not a readable glTF", readGltfMesh);
    expectError(truncated, "not a readable glTF", loadScene);

    const fs::path garbage = dir_ / "garbage.gltf";
    std::ofstream(garbage) << "{ \"asset\": ";
    expectError(garbage, "not a readable glTF", loadScene);
}

TEST_F(Gltf, BadImagesNameTheFileAndTheImage) {
    const Glb glb = emissiveBoxTexturedGlb();
    const size_t view = glb.gltf["images"][0]["bufferView"], offset = glb.gltf["bufferViews"][view]["byteOffset"];
    auto variant = [&](const std::string& name, const std::function<void(Glb&)>& change) {
        Glb copy = glb;
        change(copy);
        writeGlb(copy, dir_ / name);
        return dir_ / name;
    };
    // The fuzz_gltf finding (fuzz/regressions/gltf/): the image's bufferView ends beyond the buffer.
    const fs::path pastEnd =
        variant("past-end.glb", [&](Glb& g) { g.gltf["bufferViews"][view]["byteLength"] = g.bin.size(); });
    expectError(pastEnd, "images[0].bufferView: bufferView extends past the end of its buffer", loadScene);
    EXPECT_EQ(readGltfMesh(pastEnd).triangleCount(), 12u);  // a mesh decodes no image
    // Chunks past the end of the data are refused before libpng reads them (OpenImageIO leaks then).
    expectError(variant("truncated.glb", [&](Glb& g) { g.gltf["bufferViews"][view]["byteLength"] = 1000; }),
                "images[0]: PNG chunks run past the end of the image data", loadScene);
    expectError(variant("bad-ihdr.glb", [&](Glb& g) { g.bin.replace(offset + 16, 13, 13, 'x'); }),
                "images[0]: cannot read png image (", loadScene);
    expectError(variant("not-png.glb", [&](Glb& g) { g.bin[offset] = 'x'; }),
                "images[0]: image is neither PNG nor JPEG", loadScene);
    expectError(variant("huge.glb",
                        [&](Glb& g) {
                            // IHDR with width 20000; libpng checks the chunk's CRC, so it is recomputed.
                            const char ihdr[] = "IHDR\x00\x00\x4e\x20\x00\x00\x00\xd3\x08\x02\x00\x00\x00";
                            uint32_t crc = 0xffffffffu;
                            for (size_t i = 0; i < 17; ++i) {
                                crc ^= uint8_t(ihdr[i]);
                                for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
                            }
                            crc = ~crc;
                            g.bin.replace(offset + 12, 17, ihdr, 17);
                            for (int k = 0; k < 4; ++k) g.bin[offset + 29 + k] = char(crc >> (24 - 8 * k));
                        }),
                "images[0]: image is 20000x211, more than 16384 texels a side", loadScene);

    const fs::path missing = emissiveCopy(kGltf / "BoxTextured/glTF/BoxTextured.gltf");
    fs::remove(dir_ / "CesiumLogoFlat.png");
    expectError(missing, "images[0]: image file 'CesiumLogoFlat.png' could not be read", loadScene);
}

// The glTF file, and the buffers and images it names, must be regular files: a FIFO blocked and
// /dev/zero never ended. Each is refused at once, naming the file.
TEST_F(Gltf, SpecialFilesAreRefused) {
    ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
    fs::create_symlink("/dev/zero", dir_ / "zero");
    fs::create_symlink(dir_ / "fifo", dir_ / "fifo.gltf");
    fs::create_symlink("/dev/zero", dir_ / "zero.glb");
    expectError(dir_ / "fifo.gltf", "not a regular file (a FIFO)", loadScene);
    expectError(dir_ / "zero.glb", "not a regular file (a character device)", readGltfMesh);

    const fs::path textured = emissiveCopy(kGltf / "BoxTextured/glTF/BoxTextured.gltf");
    json gltf = json::parse(std::ifstream(textured));
    for (const char* special : {"fifo", "zero"}) {
        json buffer = gltf;
        buffer["buffers"][0]["uri"] = special;
        const fs::path bufferFile = dir_ / (std::string("buffer_") + special + ".gltf");
        std::ofstream(bufferFile) << buffer.dump();
        expectError(bufferFile, "not a regular file", loadScene);
        expectError(bufferFile, "not a regular file", readGltfMesh);
        json image = gltf;
        image["images"][0]["uri"] = special;
        const fs::path imageFile = dir_ / (std::string("image_") + special + ".gltf");
        std::ofstream(imageFile) << image.dump();
        expectError(imageFile, "images[0]: image file '" + std::string(special) + "' could not be read", loadScene);
    }
}

// A camera node whose transform is singular (scale 0) has no view direction; Embree aborted on its
// NaN rays. A node scaling a mesh beyond the coordinates ray tracing handles is refused too.
TEST_F(Gltf, SingularCamerasAndHugeNodesAreRefused) {
    json gltf = json::parse(std::ifstream(emissiveCopy(kGltf / "Cameras/glTF/Cameras.gltf")));
    json flat = gltf;
    flat["nodes"][1]["scale"] = {0.0, 0.0, 0.0};
    std::ofstream(dir_ / "flat.gltf") << flat.dump();
    expectError(dir_ / "flat.gltf", "nodes[1]: the camera's transform is singular", loadScene);
    json huge = gltf;
    huge["nodes"][0]["scale"] = {1e20, 1e20, 1e20};
    std::ofstream(dir_ / "huge.gltf") << huge.dump();
    expectError(dir_ / "huge.gltf", "meshes[0].primitives[0]: vertex", loadScene);
    expectError(dir_ / "huge.gltf", "beyond", readGltfMesh);
}

// A node chain 20,000 deep overflowed the stack; the hierarchy is walked without recursion. A node
// with two parents (glTF requires trees) is refused: its instances could multiply exponentially.
TEST_F(Gltf, DeepNodeChainsLoadAndSecondParentsAreRefused) {
    json gltf = json::parse(std::ifstream(emissiveCopy(kGltf / "Box/glTF-Embedded/Box.gltf")));
    const size_t first = gltf["nodes"].size();
    constexpr size_t kDepth = 20000;
    for (size_t i = 0; i < kDepth; ++i)
        gltf["nodes"].push_back(i + 1 < kDepth ? json{{"children", {first + i + 1}}} : json{{"mesh", 0}});
    gltf["scenes"] = json::array({{{"nodes", {first}}}});
    gltf["scene"] = 0;
    std::ofstream(dir_ / "chain.gltf") << gltf.dump();
    EXPECT_EQ(loadGltfScene(dir_ / "chain.gltf").shapes.size(), 1u);
    EXPECT_EQ(readGltfMesh(dir_ / "chain.gltf").triangleCount(), 12u);

    gltf["nodes"][first]["children"].push_back(first + kDepth - 1);  // the last node gets a second parent
    std::ofstream(dir_ / "two_parents.gltf") << gltf.dump();
    expectError(dir_ / "two_parents.gltf", "nodes[" + std::to_string(first + kDepth - 1) + "]: node is reached twice",
                loadScene);
}

// tinygltf converts extras by recursion: 100,000 nested arrays overflowed the stack.
TEST_F(Gltf, DeeplyNestedJsonIsAnError) {
    std::ifstream in(emissiveCopy(kGltf / "Box/glTF-Embedded/Box.gltf"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.erase(text.rfind('}'));
    text += ", \"extras\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
    std::ofstream(dir_ / "deep.gltf") << text;
    expectError(dir_ / "deep.gltf", "JSON arrays and objects nest more than 100 deep", loadScene);
    expectError(dir_ / "deep.gltf", "JSON arrays and objects nest more than 100 deep", readGltfMesh);
}
