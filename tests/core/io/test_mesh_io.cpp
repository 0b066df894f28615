// readMeshFile on the shared OBJ/PLY assets, small OFF/STL/OBJ files written here, and bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include <psdr/core/error.h>
#include <psdr/core/io/mesh_io.h>

namespace fs = std::filesystem;
using namespace psdr;

namespace {

const fs::path kMeshes = fs::path(PSDR_SOURCE_DIR) / "data/assets/meshes";

// A private directory per test (ctest runs tests as parallel processes).
class MeshIO : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("psdr_mesh_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                std::to_string(getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const std::string& contents) const {
        const fs::path path = dir_ / name;
        std::ofstream(path, std::ios::binary) << contents;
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

// The load must throw psdr::Error whose one-line message names the file and says `problem`.
void expectError(const fs::path& path, const std::string& problem) {
    try {
        readMeshFile(path);
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path.string()), std::string::npos) << message;
        EXPECT_NE(message.find(problem), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

void expectValid(const TriangleMesh& mesh) {
    for (const glm::uvec3& t : mesh.triangles)
        for (int c = 0; c < 3; ++c) ASSERT_LT(t[c], mesh.objectPositions.size());
    EXPECT_TRUE(mesh.cornerUVs.empty() || mesh.cornerUVs.size() == 3 * mesh.triangleCount());
    EXPECT_TRUE(mesh.cornerNormals.empty() || mesh.cornerNormals.size() == 3 * mesh.triangleCount());
}

}  // namespace

TEST_F(MeshIO, ObjCountsMatchTheAssets) {
    struct Expected {
        const char* file;
        size_t vertices, triangles;
        bool uvs, normals;
    };
    for (const Expected& e :
         {Expected{"bunny/bunny.obj", 3301, 6598, false, true}, Expected{"teapot/teapot.obj", 3644, 6320, false, false},
          Expected{"sphere/sphere.obj", 642, 1280, false, false},
          Expected{"torusknot/torusknot.obj", 880, 1760, false, false},
          Expected{"spot/spot_triangulated.obj", 2930, 5856, true, false},
          Expected{"cube/cube.obj", 26, 48, true, true}}) {
        SCOPED_TRACE(e.file);
        const TriangleMesh mesh = readMeshFile(kMeshes / e.file);
        expectValid(mesh);
        EXPECT_EQ(mesh.objectPositions.size(), e.vertices);
        EXPECT_EQ(mesh.triangleCount(), e.triangles);
        EXPECT_EQ(!mesh.cornerUVs.empty(), e.uvs);
        EXPECT_EQ(!mesh.cornerNormals.empty(), e.normals);
        EXPECT_FALSE(mesh.useVertexNormals);
    }
}

TEST_F(MeshIO, ObjCornerUVsAreFlippedToTopLeftOrigin) {
    // spot: "f 739/1 735/2 736/3" with vt 1 = (0.800375, 0.667457), vt 2 = (0.789584, 0.668215).
    const TriangleMesh spot = readMeshFile(kMeshes / "spot/spot_triangulated.obj");
    EXPECT_EQ(spot.triangles[0], glm::uvec3(738, 734, 735));
    expectNear(spot.cornerUVs[0], Vec2(0.800375f, 1.0f - 0.667457f));
    expectNear(spot.cornerUVs[1], Vec2(0.789584f, 1.0f - 0.668215f));
    // cube: "f 18/1/1 15/2/1 26/3/1" with vt 1 = (0.875, 0.625) and vn 1 = (0, 1, 0).
    const TriangleMesh cube = readMeshFile(kMeshes / "cube/cube.obj");
    EXPECT_EQ(cube.triangles[0], glm::uvec3(17, 14, 25));
    expectNear(cube.cornerUVs[0], Vec2(0.875f, 0.375f));
    expectNear(cube.cornerNormals[0], Vec3(0, 1, 0));
    expectNear(cube.cornerNormals[3], Vec3(0, 0, 1));  // second face: vn 2
}

TEST_F(MeshIO, ObjNormalsArePerCornerNotPerVertex) {
    // bunny.obj has one normal per face: "f 1//1 2//1 3//1" then "f 1//2 4//2 2//2". Vertices 1 and 2
    // are shared, so a per-vertex reading would give the two faces the same normals there.
    const TriangleMesh bunny = readMeshFile(kMeshes / "bunny/bunny.obj");
    EXPECT_EQ(bunny.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(bunny.triangles[1], glm::uvec3(0, 3, 1));
    const Vec3 n1 = glm::normalize(Vec3(0.184693f, 0.150415f, 0.971218f));
    const Vec3 n2 = glm::normalize(Vec3(0.0139144f, 0.0660142f, 0.997722f));
    for (int c = 0; c < 3; ++c) expectNear(bunny.cornerNormals[c], n1);
    for (int c = 3; c < 6; ++c) expectNear(bunny.cornerNormals[c], n2);
}

TEST_F(MeshIO, PlyCountsKeepFileVertices) {
    // bunny_lowres is non-manifold in places; OpenMesh's own importer would duplicate vertices there.
    const TriangleMesh bunny = readMeshFile(kMeshes / "bunny/bunny_lowres.ply");
    expectValid(bunny);
    EXPECT_EQ(bunny.objectPositions.size(), 453u);
    EXPECT_EQ(bunny.triangleCount(), 948u);
    expectNear(bunny.objectPositions[0], Vec3(-0.0312216f, 0.126304f, 0.00514924f));
    const TriangleMesh teapot = readMeshFile(kMeshes / "teapot/teapot.ply");
    EXPECT_EQ(teapot.objectPositions.size(), 1177u);
    EXPECT_EQ(teapot.triangleCount(), 2256u);
    expectNear(teapot.objectPositions[1], Vec3(1.4f, 0.0f, 2.4f));
}

TEST_F(MeshIO, ObjPolygonsAreFannedAndStayWeldedAcrossUVSeams) {
    // A quad and a pentagon sharing the edge 2-3, whose corners use different vt on each side.
    const fs::path path = write("polygons.obj",
                                "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 1.5 2 0\n"
                                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvt 0.25 0.25\n"
                                "vn 0 0 2\n"
                                "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                                "f 2/5 5/1 6/2 7/3 3/6\n");
    const TriangleMesh mesh = readMeshFile(path);
    expectValid(mesh);
    EXPECT_EQ(mesh.objectPositions.size(), 7u);
    ASSERT_EQ(mesh.triangleCount(), 5u);
    EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(mesh.triangles[2], glm::uvec3(1, 4, 5));
    EXPECT_EQ(mesh.triangles[4], glm::uvec3(1, 6, 2));
    // Vertex 2 (index 1) carries vt 2 in the quad and vt 5 in the pentagon.
    expectNear(mesh.cornerUVs[1], Vec2(1, 1));        // quad, vt 2 = (1, 0)
    expectNear(mesh.cornerUVs[6], Vec2(0.5f, 0.5f));  // pentagon, vt 5
    expectNear(mesh.cornerUVs[14], Vec2(0.25f, 0.75f));
    // The quad's normals are normalised; the pentagon has none and shades with its geometric normal.
    expectNear(mesh.cornerNormals[0], Vec3(0, 0, 1));
    expectNear(mesh.cornerNormals[8], Vec3(0, 0, 1));
}

TEST_F(MeshIO, OffQuadIsTriangulated) {
    const fs::path path = write("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    const TriangleMesh mesh = readMeshFile(path);
    EXPECT_EQ(mesh.objectPositions.size(), 4u);
    ASSERT_EQ(mesh.triangleCount(), 2u);
    EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));
    expectNear(mesh.objectPositions[2], Vec3(1, 1, 0));
    EXPECT_TRUE(mesh.cornerUVs.empty());
    EXPECT_TRUE(mesh.cornerNormals.empty());
}

// The OFF variants the check lets through read as written: normals (N), texture coordinates (ST),
// vertex and face colours (C), blank lines and CRLF line ends.
TEST_F(MeshIO, OffVariantsReadAsWritten) {
    const TriangleMesh normals =
        readMeshFile(write("n.off", "NOFF\r\n3 1 0\r\n0 0 0 0 0 1\r\n1 0 0 0 0 1\r\n\r\n0 1 0 0 0 1\r\n3 0 1 2\r\n"));
    ASSERT_EQ(normals.triangleCount(), 1u);
    expectNear(normals.objectPositions[2], Vec3(0, 1, 0));
    ASSERT_EQ(normals.cornerNormals.size(), 3u);
    expectNear(normals.cornerNormals[1], Vec3(0, 0, 1));
    const TriangleMesh uvs =
        readMeshFile(write("st.off", "STOFF\n3 1 0\n0 0 0 0.25 0.5\n1 0 0 1 0.5\n0 1 0 0.25 1\n3 0 1 2\n"));
    ASSERT_EQ(uvs.cornerUVs.size(), 3u);
    expectNear(uvs.cornerUVs[1], Vec2(1, 0.5f));  // v flipped: OFF has v = 0 at the bottom
    const TriangleMesh colours = readMeshFile(write("c.off",
                                                    "COFF\n4 2 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n"
                                                    "0 1 0 9 9 9\n3 0 1 2 255 0 0\n3 0 2 3 0.5 0.5 0.5 1\n"));
    ASSERT_EQ(colours.triangleCount(), 2u);
    EXPECT_EQ(colours.triangles[1], glm::uvec3(0, 2, 3));
    expectNear(colours.objectPositions[3], Vec3(0, 1, 0));
}

TEST_F(MeshIO, StlTriangleSoupIsWelded) {
    const char* ascii =
        "solid quad\n"
        "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
        "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\nendfacet\n"
        "endsolid quad\n";
    // The same two triangles as binary STL: 80-byte header, count, then normal, 3 vertices, attribute.
    std::string binary(80, ' ');
    auto append = [&binary](const void* data, size_t size) { binary.append(static_cast<const char*>(data), size); };
    const uint32_t count = 2;
    append(&count, 4);
    const float facets[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0}};
    const uint16_t attribute = 0;
    for (const auto& facet : facets) {
        append(facet, sizeof(facet));
        append(&attribute, 2);
    }
    for (const fs::path& path : {write("ascii.stl", ascii), write("binary.stl", binary)}) {
        SCOPED_TRACE(path.string());
        const TriangleMesh mesh = readMeshFile(path);
        EXPECT_EQ(mesh.objectPositions.size(), 4u);
        ASSERT_EQ(mesh.triangleCount(), 2u);
        // The shared edge uses the same two vertex indices in both triangles.
        const glm::uvec3 a = mesh.triangles[0], b = mesh.triangles[1];
        EXPECT_EQ(a[1], b[0]);
        EXPECT_EQ(a[2], b[2]);
        expectNear(mesh.objectPositions[b[1]], Vec3(1, 1, 0));
        EXPECT_TRUE(mesh.cornerNormals.empty());
    }
}

TEST_F(MeshIO, BadInputNamesTheFile) {
    expectError(dir_ / "missing.obj", "not found");
    expectError(write("mesh.xyz", "1 2 3\n"), "unsupported mesh format");
    expectError(write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no faces");
    expectError(write("degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"), "no triangles");
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    expectError(write("index.obj", triangle + "f 1 2 4\n"), "line 4: a face refers to vertex 4 of 3");
    expectError(write("negative_index.obj", triangle + "f -1 -2 -4\n"),
                "face corner '-4': refers to vertex -4 with 3 before it");
    expectError(write("zero_index.obj", triangle + "f 0 1 2\n"), "face corner '0': expected v, v/vt, v//vn or v/vt/vn");
    expectError(write("huge_index.obj", triangle + "f 1 2 3000000000\n"), "face corner '3000000000'");
    expectError(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n"),
                "line 2: a vertex needs 3 finite numbers");
    expectError(write("inf.obj", triangle + "v 0 inf 0\nf 1 2 3\n"), "line 4: a vertex needs 3 finite numbers");
    // A hex float, which OpenMesh's stream reads as 0 followed by garbage.
    expectError(write("hex.obj", triangle + "v 0x1p0 0 0\nf 1 2 3\n"), "line 4: a vertex needs 3 finite numbers");
    // OpenMesh would skip the vn line and give corner 2 the normal meant for corner 3.
    expectError(write("nan_normal.obj", triangle + "vn 0 0 1\nvn nan 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n"),
                "line 5: a normal needs 3 finite numbers");
    expectError(write("short_uv.obj", triangle + "vt 0.5\nf 1/1 2/1 3/1\n"),
                "line 4: a texture coordinate needs 2 finite numbers");
    // OpenMesh would give the face no texture coordinates at all.
    expectError(write("uv_index.obj", triangle + "vt 0 0\nvt 1 0\nf 1/1 2/2 3/3\n"),
                "a face refers to texture coordinate 3 of 2");
    expectError(write("some_uvs.obj", triangle + "vt 0 0\nf 1/1 2/1 3\n"),
                "face corner '3': texture coordinates or normals on some corners");
    expectError(write("device_mtllib.obj", "mtllib ../../../../../../../../dev/zero\n" + triangle + "f 1 2 3\n"),
                "line 1: mtllib names");
    EXPECT_EQ(readMeshFile(write("missing_mtllib.obj", "mtllib none.mtl\n" + triangle + "vt 0 0\nf 1/1 2/1 3/1\n"))
                  .triangles.size(),
              1u);
    EXPECT_EQ(readMeshFile(write("normals_only.obj", triangle + "vn 0 0 1\nf 1//1 2//1 -1//-1\n")).triangles.size(),
              1u);
    expectError(write("garbage.off", "garbage"), "could not read");
    // OpenMesh ignores the rest of the header line and reads its counts from the next one.
    const std::string offVertices = "0 0 0\n1 0 0\n0 1 0\n";
    expectError(write("counts_on_header.off", "OFF 3 1 0\n" + offVertices + "3 0 1 2\n"),
                "line 1: the counts go on the line after 'OFF'");
    expectError(write("empty.off", "OFF 0 0 0"), "line 1: the counts go on the line after 'OFF'");
    expectError(write("no_faces.off", "OFF\n0 0 0\n"), "line 2: the mesh has no faces");
    expectError(write("no_edge_count.off", "OFF\n3 1\n" + offVertices + "3 0 1 2\n"),
                "line 2: expected a line of three non-negative integers");
    expectError(write("signed_count.off", "OFF\n+3 1 0\n" + offVertices + "3 0 1 2\n"),
                "line 2: expected a line of three");
    expectError(write("comment.off", "OFF\n# a comment\n3 1 0\n" + offVertices + "3 0 1 2\n"),
                "line 2: expected a line of three");
    expectError(write("short_vertex.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                "line 3: a vertex needs 3 finite numbers");
    expectError(write("nan_vertex.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
                "line 4: a vertex needs 3 finite numbers");
    expectError(write("short_uv.off", "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1\n0 1 0 0 1\n3 0 1 2\n"),
                "line 4: a vertex needs 5 finite numbers (position, texture coordinates)");
    expectError(write("uv_colour.off", "STCOFF\n3 1 0\n"), "line 1: texture coordinates with colours");
    // Without C, OpenMesh reads a face's colour as the next face's corner count.
    expectError(write("face_colour.off", "OFF\n3 2 0\n" + offVertices + "3 0 1 2 255 0 0\n3 0 2 1\n"),
                "line 6: values after a face's 3 indices (a face colour needs a COFF header)");
    expectError(write("face_index.off", "OFF\n3 1 0\n" + offVertices + "3 0 1 3\n"),
                "line 6: face index '3' is not a vertex (0 to 2)");
    expectError(write("negative_index.off", "OFF\n3 1 0\n" + offVertices + "3 0 1 -1\n"), "face index '-1'");
    expectError(write("split_face.off", "OFF\n3 1 0\n" + offVertices + "3 0 1\n2\n"),
                "line 6: a face lists fewer indices");
    expectError(write("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"), "end_header");
    const std::string plyHeader =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const std::string plyVertices = "0 0 0\n1 0 0\n0 1 0\n";
    expectError(write("cut.ply", plyHeader + plyVertices + "3 0 1 2\n"), "ends early");
    expectError(write("hex.ply", plyHeader + "0 0 0\n0x1p0 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"),
                "vertex 1: property 'x': missing, not a number or not finite");
    expectError(write("nan.ply", plyHeader + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"), "not finite");
    expectError(write("index.ply", plyHeader + plyVertices + "3 0 1 2\n3 0 1 7\n"), "out of range");
    expectError(write("face.ply", plyHeader + plyVertices + "3 0 1 2\nv 0 1 2\n"),
                "face 1: property 'vertex_indices': expected a count n and n integers");
    expectError(write("short_face.ply", plyHeader + plyVertices + "3 0 1 2\n3 0 1\n"),
                "face 1: property 'vertex_indices': expected a count n");
    // Headers whose words OpenMesh reads differently from their lines (it then loops until memory
    // runs out): a count beyond unsigned int, keywords inside obj_info, a misplaced format line.
    const auto withHeaderLine = [&](const std::string& from, const std::string& to) {
        std::string header = plyHeader;
        return header.replace(header.find(from), from.size(), to) + plyVertices + "3 0 1 2\n3 0 2 1\n";
    };
    expectError(write("huge_count.ply", withHeaderLine("vertex 3", "vertex 4294967296")),
                "element count beyond 4294967295");
    expectError(write("signed_count.ply", withHeaderLine("vertex 3", "vertex -0")), "expected 'element NAME COUNT'");
    expectError(write("obj_info.ply", withHeaderLine("element vertex", "obj_info element x\nelement vertex")),
                "keyword 'element' inside an obj_info line");
    expectError(write("late_format.ply", withHeaderLine("format ascii 1.0\n", "comment first\nformat ascii 1.0\n")),
                "format line must be the second line");
    expectError(write("end_header_words.ply", withHeaderLine("end_header", "end_header 0 0 0")), "'end_header' alone");
    expectError(write("comment_second.ply", withHeaderLine("format ascii 1.0\n", "comment x\nformat ascii 1.0\n")),
                "format line must be the second line");
    expectError(write("vertex_list.ply",
                      withHeaderLine("property float z\n", "property float z\nproperty list uchar float w\n")),
                "no list but a face's vertex_indices and texcoord");
    expectError(write("extra_value.ply", plyHeader + "0 0 0 5\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"),
                "vertex 0: more values than the element has properties");
    expectError(write("uchar_count.ply", plyHeader + plyVertices + "3 0 1 2\n256 0 2 1\n"),
                "face 1: property 'vertex_indices'");
    expectError(write("two_vertex_face.ply", plyHeader + plyVertices + "3 0 1 2\n2 0 1\n"),
                "face 1: a face needs at least 3 vertices");
    expectError(
        write("colour_before_indices.ply", withHeaderLine("property list", "property uchar red\nproperty list")),
        "a face's first property must be its vertex_indices");
    expectError(
        write("double_colour.ply", withHeaderLine("property float z\n", "property float z\nproperty double red\n")),
        "colours must not be double");
    expectError(write("empty_element.ply", withHeaderLine("end_header", "element edge 5\nend_header")),
                "element 'edge': 5 items but no properties");
    // Harmless obj_info lines still load.
    EXPECT_EQ(readMeshFile(
                  write("obj_info_ok.ply", withHeaderLine("element vertex", "obj_info num_cols 640\nelement vertex")))
                  .triangles.size(),
              2u);

    // Binary bodies: list counts must be non-negative and inside the file, the body must start
    // where OpenMesh starts reading it (12 bytes after the last word before end_header).
    const auto binaryPly = [&](const std::string& name, const std::string& faceList, const std::string& beforeEnd,
                               int32_t count) {
        std::string ply =
            "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list " +
            faceList + " int vertex_indices\n" + beforeEnd + "end_header\n";
        const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        ply.append(reinterpret_cast<const char*>(positions), sizeof(positions));
        if (faceList == "uchar") ply.push_back(char(count));
        else
            ply.append(reinterpret_cast<const char*>(&count), 4);
        const int32_t indices[3] = {0, 1, 2};
        ply.append(reinterpret_cast<const char*>(indices), sizeof(indices));
        return write(name, ply);
    };
    EXPECT_EQ(readMeshFile(binaryPly("binary.ply", "uchar", "", 3)).triangles.size(), 1u);
    EXPECT_EQ(readMeshFile(binaryPly("binary_int_count.ply", "int", "", 3)).triangles.size(), 1u);
    expectError(binaryPly("binary_huge_list.ply", "int", "", 0x7fffffff),
                "face 0, property 'vertex_indices': the file ends early");
    expectError(binaryPly("binary_negative_list.ply", "int", "", -1),
                "face 0: property 'vertex_indices': negative list count");
    expectError(write("binary_int_x.ply",
                      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty int x\nend_header\n"),
                "binary vertex coordinates, normals and texture coordinates must have a float type");
    expectError(binaryPly("binary_two_vertex_face.ply", "uchar", "", 2), "face 0: a face needs at least 3 vertices");
    expectError(binaryPly("binary_comment_last.ply", "uchar", "comment made by a test\n", 3),
                "OpenMesh starts a binary body 12 bytes after the last header word");
    expectError(binaryPly("binary_trailing_space.ply", "uchar", "comment x\nobj_info a  \n", 3),
                "OpenMesh starts a binary body 12 bytes after the last header word");
    EXPECT_EQ(
        readMeshFile(binaryPly("binary_obj_info_last.ply", "uchar", "comment x\nobj_info a\n", 3)).triangles.size(),
        1u);

    // Cut the bunny inside its vertex block: no face survives.
    std::ifstream in(kMeshes / "bunny/bunny.obj", std::ios::binary);
    const std::string bunny((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    expectError(write("truncated.obj", bunny.substr(0, bunny.rfind('\n', bunny.size() / 5) + 1)), "no faces");
    expectError(write("cut_line.obj", bunny.substr(0, bunny.size() / 5)), "finite numbers");  // the last line cut short

    std::string stl(80, ' ');
    const uint32_t count = 1;
    stl.append(reinterpret_cast<const char*>(&count), 4);
    const float facet[12] = {0, 0, 1, 0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0};
    stl.append(reinterpret_cast<const char*>(facet), sizeof(facet));
    stl.append(2, '\0');
    expectError(write("nan.stl", stl), "not finite");
    const auto asciiStl = [](const std::string& solid, const std::string& loop) {
        return "solid " + solid + "\nfacet normal 0 0 1\n" + loop + "\nendloop\nendfacet\nendsolid\n";
    };
    expectError(write("nan_ascii.stl", asciiStl("t", "outer loop\nvertex 0 0 0\nvertex 1 nan 0\nvertex 0 1 0")),
                "line 5: expected 'vertex x y z' with finite numbers: the facet begun on line 3");
    // OpenMesh takes any line containing "outer" for the start of a facet, and the next three lines
    // for its vertices: here "facet normal 0 0 1", "outer loop" and the first vertex.
    expectError(write("outer_solid.stl", asciiStl("outerwall", "outer loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0")),
                "line 2: expected 'vertex x y z' with finite numbers: the facet begun on line 1");
    expectError(write("short_loop.stl", asciiStl("t", "outer loop\nvertex 0 0 0\nvertex 1 0 0")),
                "line 6: expected 'vertex x y z'");
    EXPECT_EQ(readMeshFile(
                  write("outer_name_ok.stl", asciiStl("wall", "OUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0")))
                  .triangles.size(),
              1u);
}
