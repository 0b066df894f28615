#include "core/mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

#include <algorithm>
#include <regex>
#include <charconv>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/gltf_loader.h"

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
    OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override { return OpenMesh::HalfedgeHandle(); }
    OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override { return OpenMesh::FaceHandle(); }
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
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

// OpenMesh's OBJ reader silently skips a `v` line whose coordinates do not parse (which includes
// nan and inf), shifting every later index. Counting the `v` lines exposes that.
size_t countObjVertexLines(const std::filesystem::path& path) {
    std::ifstream in(path);
    size_t count = 0;
    std::string line;
    while (std::getline(in, line)) {
        const size_t start = line.find_first_not_of(" \t");
        if (start != std::string::npos && line.compare(start, 1, "v") == 0 && start + 1 < line.size() &&
            std::isspace(static_cast<unsigned char>(line[start + 1])))
            ++count;
    }
    return count;
}

// OpenMesh's OBJ reader asserts (aborts the process) on a face line none of whose corners
// parses, e.g. "f /5/2". Every corner must be v, v/vt, v//vn or v/vt/vn with integer indices.
void checkObjFaces(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::string line;
    for (size_t number = 1; std::getline(in, line); ++number) {
        std::istringstream words(line);
        std::string keyword, corner;
        if (!(words >> keyword) || keyword != "f") continue;
        int corners = 0;
        for (; words >> corner; ++corners) {
            size_t slash = 0;
            for (int part = 0; part < 3 && slash != std::string::npos; ++part) {
                const size_t end = corner.find('/', slash);
                const std::string index = corner.substr(slash, end == std::string::npos ? std::string::npos : end - slash);
                const size_t sign = !index.empty() && index[0] == '-' ? 1 : 0;
                const bool integer = index.size() > sign && index.find_first_not_of("0123456789", sign) == std::string::npos;
                if (!integer && !(part > 0 && index.empty()))  // an empty vt as in v//vn is fine
                    fail(path.string(), "line " + std::to_string(number), "face corner '" + corner + "' is not v, v/vt, v//vn or v/vt/vn");
                slash = end == std::string::npos ? end : end + 1;
            }
        }
        if (corners < 3) fail(path.string(), "line " + std::to_string(number), "a face needs at least 3 corners");
    }
}

// The whole token as a base-10 integer (optional '-'), or nothing.
std::optional<long long> parseInteger(const std::string& token) {
    long long value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
    return value;
}

// OpenMesh's OFF reader trusts a face's corner count: a garbled one makes it allocate gigabytes.
// Each face line must start with a count in [3, vertex count] followed by that many indices.
void checkOffFaces(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::string line;
    size_t number = 0;
    auto nextLine = [&] {  // the next line with content, comments stripped
        while (std::getline(in, line)) {
            ++number;
            line = line.substr(0, line.find('#'));
            if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
        }
        return false;
    };
    auto bad = [&](const std::string& problem) { fail(path.string(), "line " + std::to_string(number), problem); };
    if (!nextLine()) return;  // OpenMesh rejects files without a header itself
    std::istringstream header(line);
    std::string magic;
    header >> magic;
    if (magic.find("OFF") == std::string::npos) return;
    // OpenMesh reads a garbled header such as "OFF5 1 -" as counts of its own and then adds faces
    // until memory runs out: accept only the 3D ASCII headers and counts that parse as integers.
    static const std::regex kHeader("(ST)?C?N?OFF");
    if (!std::regex_match(magic, kHeader)) bad("unsupported OFF header '" + magic + "' (OFF, COFF, NOFF, CNOFF, STOFF, ...)");
    std::vector<std::string> counts{std::istream_iterator<std::string>(header), std::istream_iterator<std::string>()};
    if (counts.empty() && nextLine()) {
        std::istringstream next(line);
        counts.assign(std::istream_iterator<std::string>(next), std::istream_iterator<std::string>());
    }
    if (!counts.empty() && counts[0] == "BINARY") bad("binary OFF files are not supported");
    auto count = [&](size_t k) { return counts.size() >= 2 ? parseInteger(counts[k]).value_or(-1) : -1; };
    const long long vertices = count(0), faces = count(1);
    if (vertices < 0 || faces < 0) bad("expected non-negative integer vertex and face counts");
    for (long long v = 0; v < vertices; ++v)
        if (!nextLine()) bad("the file ends before its " + std::to_string(vertices) + " vertices");
    // OpenMesh keeps adding faces after the end of the file until it has the announced count (a
    // header of 777777774 faces took minutes): the file must hold every face it announces.
    for (long long f = 0; f < faces; ++f) {
        if (!nextLine()) bad("the file ends before its " + std::to_string(faces) + " faces");
        std::istringstream words(line);
        long long corners = 0, index = 0;
        if (!(words >> corners) || corners < 3 || corners > vertices) bad("a face needs 3 to " + std::to_string(vertices) + " corners");
        for (long long c = 0; c < corners; ++c)
            if (!(words >> index)) bad("a face lists fewer indices than its corner count");
    }
}

bool isFiniteNumber(const std::string& token) {
    char* end = nullptr;
    const float value = std::strtof(token.c_str(), &end);
    return end != token.c_str() && *end == '\0' && std::isfinite(value);
}

// checkPly and checkStl catch what OpenMesh's readers get wrong quietly. The PLY reader never
// returns on a header without end_header and, at the end of a truncated ASCII body, repeats the
// last values; both readers turn unparsable or non-finite ASCII numbers into arbitrary finite
// ones, and the STL reader merges NaN vertices into others.
void checkPly(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path, std::ios::binary);
    std::string line;
    auto nextLine = [&] {
        if (!std::getline(in, line)) return false;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
    };
    if (!nextLine() || line != "ply") fail(file, "", "not a PLY file (the first line is not 'ply')");
    bool ascii = false, headerEnded = false;
    size_t vertices = 0, bodyLines = 0;
    std::vector<int> xyz;  // positions of x, y, z among the vertex properties
    std::string element, firstElement;
    int property = 0;
    // Elements in order: name, line count, and whether a list is their only property (faces).
    struct Element {
        std::string name;
        size_t count;
        bool listOnly;
    };
    std::vector<Element> elements;
    while (!headerEnded && nextLine()) {
        std::istringstream words(line);
        std::string keyword, a, b, c;
        words >> keyword >> a >> b >> c;
        if (keyword == "format") {
            if ((a != "ascii" && a != "binary_little_endian" && a != "binary_big_endian") || b != "1.0" || !c.empty())
                fail(file, "header line '" + line + "'", "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            ascii = a == "ascii";
        }
        // OpenMesh crashes on a property before any element.
        if (keyword == "property" && element.empty()) fail(file, "header line '" + line + "'", "property before any element");
        if (keyword == "element") {
            // OpenMesh's PLY reader loops forever on an element line it cannot parse.
            if (b.empty() || !c.empty() || b.find_first_not_of("0123456789") != std::string::npos)
                fail(file, "header line '" + line + "'", "expected 'element NAME COUNT'");
            element = a;
            if (firstElement.empty()) firstElement = a;
            property = 0;
            const size_t count = std::strtoull(b.c_str(), nullptr, 10);
            elements.push_back({a, count, false});
            bodyLines += count;
            if (element == "vertex") vertices = count;
        }
        if (keyword == "property") {
            // The same for property lines: TYPE NAME, or list COUNT_TYPE ITEM_TYPE NAME.
            static const std::set<std::string> types = {"char", "uchar", "short", "ushort", "int", "uint", "float",
                "double", "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
            std::string name, extra;
            words >> name >> extra;
            const bool list = a == "list";
            if (!(list ? types.count(b) && types.count(c) && !name.empty() && extra.empty()
                       : types.count(a) && !b.empty() && c.empty()))
                fail(file, "header line '" + line + "'", "expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
            if (element == "vertex" && (b == "x" || b == "y" || b == "z")) xyz.push_back(property);
            elements.back().listOnly = list && property == 0;
            ++property;
        }
        headerEnded = keyword == "end_header";
        if (!headerEnded && keyword != "format" && keyword != "comment" && keyword != "obj_info" && keyword != "element" &&
            keyword != "property")
            fail(file, "header line '" + line + "'", "unknown PLY header keyword '" + keyword + "'");
    }
    if (!headerEnded) fail(file, "", "PLY header has no end_header line");
    // Binary bodies: OpenMesh reports a short file, and NaN/inf reach the check after reading.
    if (!ascii) return;
    // ASCII: one element per line; coordinates are checked when the vertices come first (as usual),
    // and the lines of a list-only element (faces) must be a count n and n integers: OpenMesh's
    // reader runs out of memory on a list line it cannot parse.
    if (firstElement != "vertex") vertices = 0;
    size_t lines = 0, current = 0, firstLineOfCurrent = 0;
    while (nextLine()) {
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        while (current < elements.size() && lines >= firstLineOfCurrent + elements[current].count)
            firstLineOfCurrent += elements[current++].count;
        std::istringstream words(line);
        const std::vector<std::string> tokens{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
        if (lines < vertices) {
            for (int k : xyz)
                if (size_t(k) >= tokens.size() || !isFiniteNumber(tokens[k]))
                    fail(file, "vertex " + std::to_string(lines), "coordinate missing, not a number or not finite");
        }
        if (current < elements.size() && elements[current].listOnly) {
            // Every token an int (what OpenMesh reads), the first a count n ≥ 0 of the others.
            const auto isInt = [](const std::string& t) {
                const std::optional<long long> v = parseInteger(t);
                return v && *v >= INT32_MIN && *v <= INT32_MAX;
            };
            const bool ok = !tokens.empty() && std::all_of(tokens.begin(), tokens.end(), isInt) &&
                            *parseInteger(tokens[0]) >= 0 && tokens.size() == size_t(*parseInteger(tokens[0])) + 1;
            if (!ok)
                fail(file, elements[current].name + " " + std::to_string(lines - firstLineOfCurrent),
                     "expected a count n and n integers");
        }
        ++lines;
    }
    if (lines < bodyLines)
        fail(file, "", "file ends early: " + std::to_string(lines) + " of " + std::to_string(bodyLines) + " element lines");
}

void checkStl(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    char header[84];
    if (size >= 84 && in.read(header, 84)) {
        uint32_t facets;
        std::memcpy(&facets, header + 80, 4);
        if (size == 84 + 50 * uintmax_t(facets)) {  // binary: how OpenMesh tells the two apart
            float facet[12];
            for (uint32_t f = 0; f < facets && in.read(reinterpret_cast<char*>(facet), 48) && in.ignore(2); ++f)
                for (int k = 3; k < 12; ++k)  // the three vertices after the facet normal
                    if (!std::isfinite(facet[k])) fail(file, "facet " + std::to_string(f), "vertex coordinate is not finite");
            return;
        }
    }
    in.clear();
    in.seekg(0);
    std::string word, x, y, z;
    for (size_t vertex = 0; in >> word;)
        if (word == "vertex") {
            in >> x >> y >> z;
            if (!isFiniteNumber(x) || !isFiniteNumber(y) || !isFiniteNumber(z))
                fail(file, "vertex " + std::to_string(vertex), "coordinate missing, not a number or not finite");
            ++vertex;
        }
}

Vec3 unitOr(const std::optional<Vec3>& n, const Vec3& fallback) {
    if (!n) return fallback;
    const float length = glm::length(*n);
    return length > 0.0f ? *n / length : fallback;
}

TriangleMesh readWithOpenMesh(const std::filesystem::path& path, const std::string& ext) {
    const std::string file = path.string();
    if (ext == ".ply") checkPly(path);
    if (ext == ".stl") checkStl(path);
    if (ext == ".obj") checkObjFaces(path);
    if (ext == ".off") checkOffFaces(path);
    CornerImporter importer;
    omio::Options options = omio::Options::VertexNormal | omio::Options::VertexTexCoord | omio::Options::FaceTexCoord;
    if (!omio::IOManager().read(file, importer, options))
        fail(file, "", "OpenMesh could not read the mesh (malformed or unsupported " + ext + " file)");
    if (ext == ".obj") {
        const size_t lines = countObjVertexLines(path);
        if (lines != importer.positions.size())
            fail(file, "", std::to_string(lines - importer.positions.size()) + " of " + std::to_string(lines) +
                               " vertex lines could not be read (missing, non-numeric or non-finite coordinates)");
    }
    if (importer.facesWithBadIndex > 0)
        fail(file, "", std::to_string(importer.facesWithBadIndex) + " face(s) refer to a vertex index out of range, e.g. " +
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
        fail(file, "", importer.faces.empty() ? "the mesh has no faces"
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
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail(file, "", "mesh file not found");
    if (!std::filesystem::is_regular_file(path, ec)) fail(file, "", "not a regular file");
    const std::string ext = lowerExtension(path);
    if (ext == ".gltf" || ext == ".glb") return readGltfMesh(path);
    if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl") return readWithOpenMesh(path, ext);
    fail(file, "", "unsupported mesh format '" + ext + "' (use .obj, .ply, .off, .stl, .gltf or .glb)");
}

}  // namespace psdr
