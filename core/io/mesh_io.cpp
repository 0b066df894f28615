#include <psdr/core/io/mesh_io.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <psdr/core/error.h>
#include <psdr/core/input_file.h>
#include <psdr/core/io/gltf_loader.h>
#include <psdr/core/io/mesh_file_checks.h>

namespace psdr {
namespace {

namespace omio = OpenMesh::IO;

// Receives what OpenMesh's readers parse and keeps it as indexed polygons with per-corner
// attributes. We do not go through an OpenMesh halfedge mesh: its importer gives the faces of a
// non-manifold vertex fresh copies of their vertices (which would break welding by file index),
// leaves per-corner properties uninitialised where a face has none, and drops faces with bad
// indices without telling anyone.
class CornerImporter final : public omio::BaseImporter {
public:
    struct Face {
        std::vector<uint32_t> vertices;
        std::vector<std::optional<Vec2>> uvs;      // from OBJ's f v/vt
        std::vector<std::optional<Vec3>> normals;  // from OBJ's f v//vn
    };

    std::vector<Vec3> positions;
    std::vector<std::optional<Vec3>> vertexNormals;  // per-vertex attributes (PLY/OFF)
    std::vector<std::optional<Vec2>> vertexUVs;
    std::vector<Face> faces;
    size_t facesWithBadIndex = 0;
    std::string firstBadIndex;

    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
        positions.push_back(Vec3(p[0], p[1], p[2]));
        vertexNormals.emplace_back();
        vertexUVs.emplace_back();
        return OpenMesh::VertexHandle(int(positions.size() - 1));
    }
    OpenMesh::VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3f(0.0f)); }
    void set_point(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& p) override {
        if (valid(v)) positions[v.idx()] = Vec3(p[0], p[1], p[2]);
    }

    OpenMesh::FaceHandle add_face(const VHandles& corners) override {
        for (const OpenMesh::VertexHandle& v : corners)
            if (!valid(v)) {
                if (facesWithBadIndex++ == 0)
                    firstBadIndex = "vertex " + std::to_string(v.idx()) + " (counting from 0) of " +
                                    std::to_string(positions.size()) + " vertices";
                pendingNormals_.clear();
                return OpenMesh::FaceHandle();
            }
        Face face;
        for (const OpenMesh::VertexHandle& v : corners) {
            face.vertices.push_back(uint32_t(v.idx()));
            const auto it = pendingNormals_.find(v.idx());
            face.normals.push_back(it != pendingNormals_.end() ? std::optional<Vec3>(it->second) : std::nullopt);
        }
        face.uvs.resize(corners.size());
        pendingNormals_.clear();
        faces.push_back(std::move(face));
        return OpenMesh::FaceHandle(int(faces.size() - 1));
    }

    // OBJ: the texcoords of one face, starting at the corner whose vertex is `first`.
    void add_face_texcoords(OpenMesh::FaceHandle f, OpenMesh::VertexHandle first,
                            const std::vector<OpenMesh::Vec2f>& uvs) override {
        if (!f.is_valid() || size_t(f.idx()) >= faces.size()) return;
        Face& face = faces[f.idx()];
        if (uvs.size() != face.vertices.size()) return;  // face with a repeated vertex: corners don't line up
        const auto start = std::find(face.vertices.begin(), face.vertices.end(), uint32_t(first.idx()));
        if (start == face.vertices.end()) return;
        const size_t offset = size_t(start - face.vertices.begin()), n = face.vertices.size();
        for (size_t i = 0; i < n; ++i) face.uvs[(offset + i) % n] = Vec2(uvs[i][0], uvs[i][1]);
    }

    // OBJ reports a corner normal as a vertex normal just before adding the face; PLY/OFF report
    // true vertex normals. Both views are kept; the caller picks by format.
    void set_normal(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& n) override {
        if (!valid(v)) return;
        vertexNormals[v.idx()] = Vec3(n[0], n[1], n[2]);
        pendingNormals_[v.idx()] = Vec3(n[0], n[1], n[2]);
    }
    void set_normal(OpenMesh::VertexHandle v, const OpenMesh::Vec3d& n) override { set_normal(v, OpenMesh::Vec3f(n)); }
    void set_texcoord(OpenMesh::VertexHandle v, const OpenMesh::Vec2f& uv) override {
        if (valid(v)) vertexUVs[v.idx()] = Vec2(uv[0], uv[1]);
    }

    size_t n_vertices() const override { return positions.size(); }
    size_t n_faces() const override { return faces.size(); }
    size_t n_edges() const override { return 0; }

    // What the readers may report that a renderer does not use.
    OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override {
        return OpenMesh::HalfedgeHandle();
    }
    OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override { return OpenMesh::FaceHandle(); }
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                            const std::vector<OpenMesh::Vec3f>&) override {}
    void set_face_texindex(OpenMesh::FaceHandle, int) override {}
    void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
    void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f&) override {}
    void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f&) override {}
    void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}  // STL facet normals
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}

private:
    bool valid(OpenMesh::VertexHandle v) const { return v.is_valid() && size_t(v.idx()) < positions.size(); }

    std::unordered_map<int, Vec3> pendingNormals_;
};

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

Vec3 unitOr(const std::optional<Vec3>& n, const Vec3& fallback) {
    if (!n) return fallback;
    const float length = glm::length(*n);
    return length > 0.0f ? *n / length : fallback;
}

TriangleMesh readWithOpenMesh(const std::filesystem::path& path, const std::string& ext) {
    const std::string file = path.string();
    if (ext == ".ply") checkPlyFile(path);
    if (ext == ".stl") checkStlFile(path);
    if (ext == ".obj") checkObjFile(path);
    if (ext == ".off") checkOffFile(path);
    CornerImporter importer;
    omio::Options options = omio::Options::VertexNormal | omio::Options::VertexTexCoord | omio::Options::FaceTexCoord;
    if (!omio::IOManager().read(file, importer, options))
        fail(file, "", "OpenMesh could not read the mesh (malformed or unsupported " + ext + " file)");
    if (importer.facesWithBadIndex > 0)
        fail(file, "",
             std::to_string(importer.facesWithBadIndex) + " face(s) refer to a vertex index out of range, e.g. " +
                 importer.firstBadIndex);

    TriangleMesh mesh;
    mesh.objectPositions = std::move(importer.positions);
    for (size_t v = 0; v < mesh.objectPositions.size(); ++v)
        if (!isFinite(mesh.objectPositions[v])) fail(file, "", "vertex " + std::to_string(v) + " is not finite");

    // OBJ attributes belong to face corners, PLY/OFF ones to vertices. STL carries only facet
    // normals, which are geometric normals anyway.
    const bool perCorner = ext == ".obj", perVertex = ext == ".ply" || ext == ".off";
    bool anyUV = false, anyNormal = false;
    struct Corner {
        std::optional<Vec2> uv;
        std::optional<Vec3> normal;
    };
    std::vector<Corner> corners;
    for (const CornerImporter::Face& face : importer.faces) {
        // A face needs three distinct vertices to have an area (and a defined orientation).
        std::vector<uint32_t> distinct = face.vertices;
        std::sort(distinct.begin(), distinct.end());
        if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() < 3) continue;
        auto corner = [&](size_t i) {
            Corner c;
            if (perCorner) {
                c.uv = face.uvs[i];
                c.normal = face.normals[i];
            } else if (perVertex) {
                c.uv = importer.vertexUVs[face.vertices[i]];
                c.normal = importer.vertexNormals[face.vertices[i]];
            }
            anyUV |= c.uv.has_value();
            anyNormal |= c.normal.has_value();
            return c;
        };
        // Fan triangulation around the first corner.
        for (size_t i = 1; i + 1 < face.vertices.size(); ++i) {
            mesh.triangles.push_back({face.vertices[0], face.vertices[i], face.vertices[i + 1]});
            corners.push_back(corner(0));
            corners.push_back(corner(i));
            corners.push_back(corner(i + 1));
        }
    }
    if (mesh.triangles.empty())
        fail(file, "",
             importer.faces.empty() ? "the mesh has no faces"
                                    : "the mesh has no triangles (every face repeats a vertex)");

    if (anyUV) {
        mesh.cornerUVs.reserve(corners.size());
        // OBJ, PLY and OFF texture coordinates have v = 0 at the bottom of the image; ours at the top.
        for (const Corner& c : corners) {
            const Vec2 uv = c.uv.value_or(Vec2(0.0f));
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) fail(file, "", "a texture coordinate is not finite");
            mesh.cornerUVs.push_back(Vec2(uv.x, 1.0f - uv.y));
        }
    }
    if (anyNormal) {
        mesh.cornerNormals.reserve(corners.size());
        for (size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3& tri = mesh.triangles[t];
            const Vec3& p0 = mesh.objectPositions[tri[0]];
            const Vec3 g = glm::cross(mesh.objectPositions[tri[1]] - p0, mesh.objectPositions[tri[2]] - p0);
            const Vec3 geometric = unitOr(g, Vec3(0.0f, 0.0f, 1.0f));
            for (int c = 0; c < 3; ++c) {
                const std::optional<Vec3>& n = corners[3 * t + c].normal;
                if (n && !isFinite(*n)) fail(file, "", "a vertex normal is not finite");
                // Corners the file gave no (or a zero) normal shade with the geometric normal.
                mesh.cornerNormals.push_back(unitOr(n, geometric));
            }
        }
    }
    return mesh;
}

}  // namespace

TriangleMesh readMeshFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    checkInputFile(path);  // OpenMesh and the checks open it by name
    const std::string ext = lowerExtension(path);
    if (ext == ".gltf" || ext == ".glb") return readGltfMesh(path);
    if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl") return readWithOpenMesh(path, ext);
    fail(file, "", "unsupported mesh format '" + ext + "' (use .obj, .ply, .off, .stl, .gltf or .glb)");
}

}  // namespace psdr
