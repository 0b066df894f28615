// Procedural triangle meshes for the generated scenes, and writing meshes as OBJ files.
// Every closed part is welded (neighbouring faces share vertex indices) so that silhouette edges
// are found on it; faces are counter-clockwise seen from outside.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>
#include <glm/glm.hpp>

namespace psdr::paper_scenes {

using glm::dvec2;
using glm::dvec3;

struct Mesh {
    std::vector<dvec3> positions;
    std::vector<glm::uvec3> triangles;
    std::vector<dvec2> uvs;               // empty, or texture coordinates (v = 0 at the image top)
    std::vector<glm::uvec3> uvTriangles;  // the uv indices of each triangle's corners

    uint32_t addVertex(const dvec3& p);
    // A triangle (or quad a-b-c-d, split along a-c) wound so that its normal points along `outward`.
    void addTriangle(uint32_t a, uint32_t b, uint32_t c, const dvec3& outward);
    void addQuad(uint32_t a, uint32_t b, uint32_t c, uint32_t d, const dvec3& outward);
};

// A unit vector perpendicular to d (d normalised), and the third one completing a right-handed frame.
void perpendicularFrame(const dvec3& d, dvec3& u, dvec3& v);

void addBox(Mesh& mesh, const dvec3& lo, const dvec3& hi);
// A closed prism with `sides` sides around the segment from → to; the caps are fans around their
// centres, so no cap triangle is a sliver.
void addCylinder(Mesh& mesh, const dvec3& from, const dvec3& to, double radius, int sides);
// A flat ring (an annulus of thickness `thickness` along `axis`), e.g. the bow of a key.
void addRing(Mesh& mesh, const dvec3& centre, const dvec3& axis, double innerRadius, double outerRadius,
             double thickness, int segments);

// The (p, q) torus knot on a torus of radii (2, 1) scaled by `scale`, swept by a circular tube.
// The tube follows the curve's Frenet frame, which closes up without twist because the curve is
// periodic and nowhere straight.
Mesh torusKnot(int p, int q, double scale, double tubeRadius, int segments, int sides);

// z = height(x, y) over the rectangle [−w/2, w/2] × [−h/2, h/2] on nx × ny quads, facing +z.
Mesh heightField(dvec2 size, int nx, int ny, const std::function<double(double, double)>& height);

// Cylindrical texture coordinates about the y axis: u = azimuth, v = 0 at the top of the mesh.
// Corners of triangles that straddle the seam get u + 1 (textures repeat), so no triangle's
// uvs sweep backwards across the whole image.
void addCylindricalUVs(Mesh& mesh);

// OBJ text: the comment lines, then v, vt and f lines with fixed number formatting.
void writeObj(const Mesh& mesh, const std::filesystem::path& path, const std::string& comment);

}  // namespace psdr::paper_scenes
