#include <psdr/core/surface_point.h>

namespace psdr {

SurfacePoint resolveSurfacePoint(const Scene& scene, uint32_t triangle, Vec2 bary) {
    const TriangleRef ref = scene.locate(triangle);
    const Shape& shape = scene.shapes[ref.shape];
    const TriangleMesh& mesh = shape.mesh;
    SurfacePoint sp;
    sp.triangle = triangle;
    sp.bary = bary;
    sp.position = mesh.point(ref.local, bary);
    sp.geometricNormal = glm::normalize(mesh.areaNormal(ref.local));
    sp.shadingNormal = sp.geometricNormal;
    if (mesh.useVertexNormals) {
        const Mat3 normalMatrix = glm::transpose(glm::inverse(Mat3(mesh.transform.toWorld())));
        const size_t c = 3 * size_t(ref.local);
        const Vec3 n = (1.0f - bary.x - bary.y) * mesh.cornerNormals[c] + bary.x * mesh.cornerNormals[c + 1] +
                       bary.y * mesh.cornerNormals[c + 2];
        const Vec3 world = normalMatrix * n;
        if (glm::dot(world, world) > 0.0f) sp.shadingNormal = glm::normalize(world);
    }
    sp.uv = mesh.uv(ref.local, bary);
    sp.material = shape.material >= 0 ? &scene.materials[shape.material] : nullptr;
    sp.emitter = shape.emitter >= 0 ? &scene.emitters[shape.emitter] : nullptr;
    return sp;
}

}  // namespace psdr
