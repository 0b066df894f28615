#include <psdr/integrators/secondary_boundary/secondary_path.h>

#include <cmath>
#include <psdr/core/surface_point.h>
#include <psdr/integrators/secondary_boundary/boundary_jacobian.h>

namespace psdr {

SecondaryPath connectSecondaryPath(const Scene& scene, const RayTracer& tracer, const Camera& camera,
                                   const MeshEdge& edge, const Vec3& xB, const LightSample& y, const LightVertex& light,
                                   PassStatistics& count) {
    SecondaryPath path;
    if (light.atInfinity || !light.emitter) return path;  // environment light has no secondary term yet
    const TriangleMesh& mesh = scene.shapes[edge.shape].mesh;
    const Vec3 x0 = light.position, n0 = light.normal;
    const Vec3 toEdge = xB - x0;
    const float d0 = glm::length(toEdge);
    if (!(d0 > 0.0f)) return path;
    const Vec3 w = toEdge / d0;
    if (!(glm::dot(n0, w) > 0.0f)) return path;  // one-sided emitters

    // Silhouette test: the edge's faces on one side of the plane through the edge and x0.
    const Vec3 e = glm::normalize(mesh.positions[edge.v1] - mesh.positions[edge.v0]);
    const Vec3 planeNormal = glm::cross(toEdge, e);
    const float planeLength = glm::length(planeNormal);
    if (!(planeLength > 1e-6f * d0)) return path;  // edge along the ray
    const Vec3 nt = planeNormal / planeLength;
    const float side0 = glm::dot(nt, mesh.positions[edge.opposite0] - xB);
    if (!edge.isBoundary() && !(side0 * glm::dot(nt, mesh.positions[edge.opposite1] - xB) > 0.0f)) return path;
    if (side0 == 0.0f) return path;

    ++count.rays;
    if (tracer.occluded(tracer.segment(x0, xB))) return path;
    ++count.rays;
    const std::optional<Hit> hit = tracer.intersect(Ray{xB, w, tracer.epsilon()});
    if (!hit) return path;
    path.reachedReceiver = true;
    path.receiverTriangle = hit->triangle;
    path.receiverBary = hit->bary;
    const SurfacePoint x1 = resolveSurfacePoint(scene, hit->triangle, hit->bary);
    if (!x1.material) return path;

    // S.3: the camera centre x2, the pixel x1 lands in, and W_e G(x1↔x2) (docs/derivations.md §1).
    const std::optional<Vec2> film = camera.project(x1.position);
    if (!film || film->x < 0.0f || film->y < 0.0f || film->x >= float(camera.width()) ||
        film->y >= float(camera.height()))
        return path;
    const Vec3 toEye = camera.eye() - x1.position;
    const float eyeDistance = glm::length(toEye);
    const LightContribution c = unshadowedContribution(x1, toEye / eyeDistance, light, tracer, scene);
    if (c.value == Color(0.0f)) return path;
    ++count.rays;
    if (tracer.occluded(tracer.segment(x1.position, camera.eye()))) return path;
    const float cosCamera = std::abs(glm::dot(x1.geometricNormal, toEye)) / eyeDistance;
    const float importance = camera.filmDensity(-toEye / eyeDistance) * cosCamera / (eyeDistance * eyeDistance);
    const float J = secondaryBoundaryJacobian(xB, e, x0, n0, x1.position, x1.geometricNormal);
    const Color value = c.value * (importance * J);
    if (!(J > 0.0f) || !isFinite(value)) return path;

    const Vec3 tangent = nt - glm::dot(nt, n0) * n0;
    const float tangentLength = glm::length(tangent);
    if (!(tangentLength > 0.0f)) return path;
    path.valid = true;
    path.pixel = int(film->y) * camera.width() + int(film->x);
    path.value = value;
    path.normal = tangent * (std::copysign(1.0f, side0) / tangentLength);
    path.emitterTriangle = y.triangle;
    return path;
}

}  // namespace psdr
