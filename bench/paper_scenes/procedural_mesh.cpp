#include "procedural_mesh.h"

#include <cmath>
#include <map>
#include <numbers>
#include "reproducible_output.h"

namespace psdr::paper_scenes {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// One ring of `sides` vertices around `centre` in the plane spanned by u and v.
std::vector<uint32_t> addCircle(Mesh& mesh, const dvec3& centre, const dvec3& u, const dvec3& v, double radius,
                                int sides) {
    std::vector<uint32_t> ring;
    for (int i = 0; i < sides; ++i) {
        const double phi = kTwoPi * i / sides;
        ring.push_back(mesh.addVertex(centre + radius * (std::cos(phi) * u + std::sin(phi) * v)));
    }
    return ring;
}

// Quads between two rings of equal size; `outward(i)` is the direction faces at i point to.
void connectRings(Mesh& mesh, const std::vector<uint32_t>& a, const std::vector<uint32_t>& b,
                  const std::function<dvec3(size_t)>& outward) {
    const size_t n = a.size();
    for (size_t i = 0; i < n; ++i) {
        const size_t j = (i + 1) % n;
        mesh.addQuad(a[i], a[j], b[j], b[i], outward(i));
    }
}

void addFan(Mesh& mesh, const dvec3& centre, const std::vector<uint32_t>& ring, const dvec3& outward) {
    const uint32_t c = mesh.addVertex(centre);
    for (size_t i = 0; i < ring.size(); ++i) mesh.addTriangle(c, ring[i], ring[(i + 1) % ring.size()], outward);
}

dvec3 torusKnotPoint(int p, int q, double t) {
    const double r = std::cos(q * t) + 2.0;
    return {r * std::cos(p * t), r * std::sin(p * t), -std::sin(q * t)};
}

}  // namespace

uint32_t Mesh::addVertex(const dvec3& p) {
    positions.push_back(p);
    return uint32_t(positions.size() - 1);
}

void Mesh::addTriangle(uint32_t a, uint32_t b, uint32_t c, const dvec3& outward) {
    const dvec3 normal = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    triangles.push_back(glm::dot(normal, outward) >= 0.0 ? glm::uvec3(a, b, c) : glm::uvec3(a, c, b));
}

void Mesh::addQuad(uint32_t a, uint32_t b, uint32_t c, uint32_t d, const dvec3& outward) {
    addTriangle(a, b, c, outward);
    addTriangle(a, c, d, outward);
}

void perpendicularFrame(const dvec3& d, dvec3& u, dvec3& v) {
    const dvec3 helper = std::abs(d.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    u = glm::normalize(glm::cross(helper, d));
    v = glm::cross(d, u);
}

void addBox(Mesh& mesh, const dvec3& lo, const dvec3& hi) {
    uint32_t corner[8];  // bit 0: x, bit 1: y, bit 2: z (0 = lo, 1 = hi)
    for (int i = 0; i < 8; ++i)
        corner[i] = mesh.addVertex({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    for (int axis = 0; axis < 3; ++axis) {
        const int a = 1 << ((axis + 1) % 3), b = 1 << ((axis + 2) % 3), side = 1 << axis;
        for (int s = 0; s < 2; ++s) {
            dvec3 outward(0.0);
            outward[axis] = s ? 1.0 : -1.0;
            const int base = s ? side : 0;
            mesh.addQuad(corner[base], corner[base | a], corner[base | a | b], corner[base | b], outward);
        }
    }
}

void addCylinder(Mesh& mesh, const dvec3& from, const dvec3& to, double radius, int sides) {
    const dvec3 axis = glm::normalize(to - from);
    dvec3 u, v;
    perpendicularFrame(axis, u, v);
    const auto bottom = addCircle(mesh, from, u, v, radius, sides), top = addCircle(mesh, to, u, v, radius, sides);
    connectRings(mesh, bottom, top, [&](size_t i) { return mesh.positions[bottom[i]] - from; });
    addFan(mesh, from, bottom, -axis);
    addFan(mesh, to, top, axis);
}

void addRing(Mesh& mesh, const dvec3& centre, const dvec3& axis, double innerRadius, double outerRadius,
             double thickness, int segments) {
    const dvec3 n = glm::normalize(axis), half = 0.5 * thickness * n;
    dvec3 u, v;
    perpendicularFrame(n, u, v);
    const auto outerLow = addCircle(mesh, centre - half, u, v, outerRadius, segments);
    const auto outerHigh = addCircle(mesh, centre + half, u, v, outerRadius, segments);
    const auto innerLow = addCircle(mesh, centre - half, u, v, innerRadius, segments);
    const auto innerHigh = addCircle(mesh, centre + half, u, v, innerRadius, segments);
    const auto radial = [&](size_t i) { return mesh.positions[outerLow[i]] - (centre - half); };
    connectRings(mesh, outerLow, outerHigh, radial);
    connectRings(mesh, innerLow, innerHigh, [&](size_t i) { return -radial(i); });
    connectRings(mesh, innerHigh, outerHigh, [&](size_t) { return n; });
    connectRings(mesh, innerLow, outerLow, [&](size_t) { return -n; });
}

Mesh torusKnot(int p, int q, double scale, double tubeRadius, int segments, int sides) {
    Mesh mesh;
    std::vector<std::vector<uint32_t>> rings;
    std::vector<dvec3> centres;
    const double h = 1e-4;
    for (int i = 0; i < segments; ++i) {
        const double t = kTwoPi * i / segments;
        const dvec3 c = torusKnotPoint(p, q, t), before = torusKnotPoint(p, q, t - h),
                    after = torusKnotPoint(p, q, t + h);
        const dvec3 tangent = glm::normalize(after - before), bend = after - 2.0 * c + before;
        const dvec3 normal = glm::normalize(bend - glm::dot(bend, tangent) * tangent);
        centres.push_back(scale * c);
        rings.push_back(addCircle(mesh, centres.back(), normal, glm::cross(tangent, normal), tubeRadius, sides));
    }
    for (size_t i = 0; i < rings.size(); ++i) {
        const auto& ring = rings[i];
        connectRings(mesh, ring, rings[(i + 1) % rings.size()],
                     [&](size_t j) { return mesh.positions[ring[j]] - centres[i]; });
    }
    return mesh;
}

Mesh heightField(dvec2 size, int nx, int ny, const std::function<double(double, double)>& height) {
    Mesh mesh;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            const double x = size.x * (double(i) / nx - 0.5), y = size.y * (0.5 - double(j) / ny);
            mesh.addVertex({x, y, height(x, y)});
        }
    const auto index = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            mesh.addQuad(index(i, j), index(i, j + 1), index(i + 1, j + 1), index(i + 1, j), dvec3(0, 0, 1));
    return mesh;
}

void addCylindricalUVs(Mesh& mesh) {
    double top = -INFINITY, bottom = INFINITY;
    for (const dvec3& p : mesh.positions) {
        top = std::max(top, p.y);
        bottom = std::min(bottom, p.y);
    }
    mesh.uvs.clear();
    for (const dvec3& p : mesh.positions)
        mesh.uvs.push_back({std::atan2(p.x, p.z) / kTwoPi + 0.5, (top - p.y) / (top - bottom)});
    std::map<uint32_t, uint32_t> shifted;  // vertex → its uv with u + 1
    mesh.uvTriangles = mesh.triangles;
    for (glm::uvec3& corners : mesh.uvTriangles) {
        const double lo = std::min({mesh.uvs[corners[0]].x, mesh.uvs[corners[1]].x, mesh.uvs[corners[2]].x});
        const double hi = std::max({mesh.uvs[corners[0]].x, mesh.uvs[corners[1]].x, mesh.uvs[corners[2]].x});
        if (hi - lo <= 0.5) continue;
        for (int c = 0; c < 3; ++c) {
            if (mesh.uvs[corners[c]].x >= 0.5) continue;
            auto [it, added] = shifted.try_emplace(corners[c], uint32_t(mesh.uvs.size()));
            if (added) mesh.uvs.push_back(mesh.uvs[corners[c]] + dvec2(1.0, 0.0));
            corners[c] = it->second;
        }
    }
}

void writeObj(const Mesh& mesh, const std::filesystem::path& path, const std::string& comment) {
    std::string text;
    size_t start = 0;
    while (start < comment.size()) {
        const size_t end = std::min(comment.find('\n', start), comment.size());
        text += "# " + comment.substr(start, end - start) + "\n";
        start = end + 1;
    }
    for (const dvec3& p : mesh.positions)
        text += "v " + formatNumber(p.x) + " " + formatNumber(p.y) + " " + formatNumber(p.z) + "\n";
    for (const dvec2& uv : mesh.uvs)
        text += "vt " + formatNumber(uv.x) + " " + formatNumber(1.0 - uv.y) + "\n";  // OBJ: v = 0 at the bottom
    const bool textured = !mesh.uvTriangles.empty();
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        text += "f";
        for (int c = 0; c < 3; ++c) {
            // Appended piecewise: `" " + std::to_string(...)` trips GCC 12's false -Wrestrict.
            (text += ' ') += std::to_string(mesh.triangles[t][c] + 1);
            if (textured) (text += '/') += std::to_string(mesh.uvTriangles[t][c] + 1);
        }
        text += "\n";
    }
    writeTextFile(path, text);
}

}  // namespace psdr::paper_scenes
