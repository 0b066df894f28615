#include <psdr/core/mesh.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <psdr/core/error.h>

namespace psdr {

std::string coordinateProblem(const Vec3& p) {
    if (!isFinite(p)) return "is not finite";
    if (maxComponent(glm::abs(p)) <= kMaxCoordinate) return "";
    std::ostringstream text;
    text << "lies at (" << p.x << ", " << p.y << ", " << p.z << "), beyond ±" << kMaxCoordinate
         << ", the coordinates ray tracing handles";
    return text.str();
}

void checkWorldPositions(const std::vector<Vec3>& positions, const std::string& file, const std::string& field) {
    for (size_t v = 0; v < positions.size(); ++v)
        if (const std::string problem = coordinateProblem(positions[v]); !problem.empty())
            fail(file, field, "vertex " + std::to_string(v) + " " + problem);
}

void TriangleMesh::enableDisplacement() {
    if (displacement) return;
    Displacement d;
    d.base = objectPositions;
    // Area-weighted normals accumulated on welded positions, so seams (duplicated vertices) move
    // together and the surface does not crack.
    std::map<std::tuple<float, float, float>, Vec3> normals;
    for (const glm::uvec3& t : triangles) {
        const Vec3 n =
            glm::cross(objectPositions[t[1]] - objectPositions[t[0]], objectPositions[t[2]] - objectPositions[t[0]]);
        for (int c = 0; c < 3; ++c) {
            const Vec3& p = objectPositions[t[c]];
            normals[{p.x, p.y, p.z}] += n;
        }
    }
    d.directions.resize(objectPositions.size(), Vec3(0.0f));
    for (size_t v = 0; v < objectPositions.size(); ++v) {
        const Vec3& p = objectPositions[v];
        const auto it = normals.find({p.x, p.y, p.z});
        if (it != normals.end() && glm::length(it->second) > 0.0f) d.directions[v] = glm::normalize(it->second);
    }
    d.heights.assign(objectPositions.size(), 0.0f);
    displacement = std::move(d);
}

void TriangleMesh::updateWorldPositions() {
    if (displacement)
        for (size_t v = 0; v < objectPositions.size(); ++v)
            objectPositions[v] = displacement->base[v] + displacement->heights[v] * displacement->directions[v];
    const Mat4 m = transform.toWorld();
    positions.resize(objectPositions.size());
    for (size_t i = 0; i < objectPositions.size(); ++i) positions[i] = Vec3(m * Vec4(objectPositions[i], 1.0f));
}

Vec3 TriangleMesh::areaNormal(size_t tri) const {
    const glm::uvec3& t = triangles[tri];
    return glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]);
}

Vec2 TriangleMesh::uv(size_t tri, Vec2 b) const {
    if (cornerUVs.empty()) return b;
    return (1.0f - b.x - b.y) * cornerUVs[3 * tri] + b.x * cornerUVs[3 * tri + 1] + b.y * cornerUVs[3 * tri + 2];
}

Vec3 TriangleMesh::point(size_t tri, Vec2 b) const {
    const glm::uvec3& t = triangles[tri];
    return (1.0f - b.x - b.y) * positions[t[0]] + b.x * positions[t[1]] + b.y * positions[t[2]];
}

TriangleMesh makeRectangle(float w, float h) {
    TriangleMesh mesh;
    // Counter-clockwise seen from +z, so the geometric normal is +z.
    mesh.objectPositions = {{-w / 2, -h / 2, 0}, {w / 2, -h / 2, 0}, {w / 2, h / 2, 0}, {-w / 2, h / 2, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    // uv (0,0) at (-w/2, +h/2), (1,1) at (+w/2, -h/2).
    const Vec2 uv[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    for (const glm::uvec3& t : mesh.triangles)
        for (int c = 0; c < 3; ++c) mesh.cornerUVs.push_back(uv[t[c]]);
    return mesh;
}

TriangleMesh makeDisk(float radius, int segments) {
    TriangleMesh mesh;
    mesh.objectPositions.push_back(Vec3(0.0f));
    for (int i = 0; i < segments; ++i) {
        const float phi = 2.0f * kPi * float(i) / float(segments);
        mesh.objectPositions.push_back(Vec3(radius * std::cos(phi), radius * std::sin(phi), 0.0f));
    }
    for (int i = 0; i < segments; ++i)
        mesh.triangles.push_back({0u, unsigned(1 + i), unsigned(1 + (i + 1) % segments)});
    for (const glm::uvec3& t : mesh.triangles)
        for (int c = 0; c < 3; ++c) {
            const Vec3 p = mesh.objectPositions[t[c]] / radius;
            mesh.cornerUVs.push_back(Vec2(0.5f + 0.5f * p.x, 0.5f - 0.5f * p.y));
        }
    return mesh;
}

TriangleMesh makeCube(float size) {
    TriangleMesh mesh;
    const float s = size / 2;
    for (int i = 0; i < 8; ++i) mesh.objectPositions.push_back(Vec3(i & 1 ? s : -s, i & 2 ? s : -s, i & 4 ? s : -s));
    // Two outward-facing triangles per face; 8 welded vertices, uv per corner per face.
    const unsigned faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    const Vec2 uv[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    for (const auto& f : faces) {
        mesh.triangles.push_back({f[0], f[1], f[2]});
        mesh.triangles.push_back({f[0], f[2], f[3]});
        for (int c : {0, 1, 2, 0, 2, 3}) mesh.cornerUVs.push_back(uv[c]);
    }
    return mesh;
}

TriangleMesh makeSphere(float radius, int subdivisions) {
    // Subdivided icosahedron projected to the sphere; midpoints shared so the mesh stays welded.
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    std::vector<glm::uvec3> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (Vec3& p : v) p = glm::normalize(p);
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<unsigned, unsigned>, unsigned> midpoint;
        auto mid = [&](unsigned a, unsigned b) {
            const auto key = std::minmax(a, b);
            auto [it, inserted] = midpoint.try_emplace(key, unsigned(v.size()));
            if (inserted) v.push_back(glm::normalize(v[a] + v[b]));
            return it->second;
        };
        std::vector<glm::uvec3> next;
        for (const glm::uvec3& tri : f) {
            const unsigned a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
            next.insert(next.end(), {{tri[0], a, c}, {tri[1], b, a}, {tri[2], c, b}, {a, b, c}});
        }
        f = std::move(next);
    }
    TriangleMesh mesh;
    for (const Vec3& p : v) mesh.objectPositions.push_back(radius * p);
    mesh.triangles = std::move(f);
    for (const glm::uvec3& tri : mesh.triangles)
        for (int c = 0; c < 3; ++c) {
            mesh.cornerNormals.push_back(v[tri[c]]);
            const Vec3& p = v[tri[c]];
            mesh.cornerUVs.push_back(
                Vec2(0.5f + std::atan2(p.x, -p.z) / (2 * kPi), std::acos(std::clamp(p.y, -1.0f, 1.0f)) / kPi));
        }
    return mesh;
}

}  // namespace psdr
