#include <psdr/geometry/silhouette.h>

#include <algorithm>

namespace psdr {

namespace {

// Signed side of the camera centre relative to a triangle's plane (> 0: front faces the camera).
float facing(const TriangleMesh& mesh, uint32_t t, const Vec3& eye) {
    return glm::dot(mesh.areaNormal(t), eye - mesh.vertex(t, 0));
}

// Liang–Barsky clip of the film segment a + t(b − a), t in [t0, t1], to [0, W] × [0, H].
bool clipToFilm(Vec2 a, Vec2 b, float w, float h, float& t0, float& t1) {
    const Vec2 d = b - a;
    const float p[4] = {-d.x, d.x, -d.y, d.y}, q[4] = {a.x, w - a.x, a.y, h - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0f) {
            if (q[i] < 0.0f) return false;
            continue;
        }
        const float r = q[i] / p[i];
        if (p[i] < 0.0f) t0 = std::max(t0, r);
        else
            t1 = std::min(t1, r);
    }
    return t0 < t1;
}

}  // namespace

SilhouetteSampler::SilhouetteSampler(const Scene& scene, const Camera& camera, std::span<const MeshEdge> edges)
    : scene_(scene), camera_(camera), edges_(edges) {
    const Vec3 eye = camera.eye();
    const float nearDepth = 1e-4f * std::max(scene.bounds().radius(), 1e-3f);
    std::vector<float> lengths;
    for (uint32_t i = 0; i < edges_.size(); ++i) {
        const MeshEdge& e = edges_[i];
        const TriangleMesh& mesh = scene.shapes[e.shape].mesh;
        const float f0 = facing(mesh, e.face0, eye);
        const bool boundary = e.isBoundary();
        if (!boundary && (f0 > 0.0f) == (facing(mesh, e.face1, eye) > 0.0f)) continue;  // not a contour
        Vec3 p0 = mesh.positions[e.v0], p1 = mesh.positions[e.v1];
        // Clip the 3D edge against the near plane so both ends project.
        float ua = 0.0f, ub = 1.0f;
        const float z0 = glm::dot(p0 - eye, camera.forward()), z1 = glm::dot(p1 - eye, camera.forward());
        if (z0 < nearDepth && z1 < nearDepth) continue;
        if (z0 < nearDepth) ua = (nearDepth - z0) / (z1 - z0);
        if (z1 < nearDepth) ub = (nearDepth - z0) / (z1 - z0);
        const Vec3 a3 = glm::mix(p0, p1, ua), b3 = glm::mix(p0, p1, ub);
        const auto a = camera.project(a3), b = camera.project(b3);
        if (!a || !b || *a == *b) continue;
        // The occluder lies on the side of the projected front face (both faces of a contour
        // project to the same side; on a boundary edge it is the only face).
        const bool frontIsFace0 = boundary || f0 > 0.0f;
        const auto opposite = camera.project(mesh.positions[frontIsFace0 ? e.opposite0 : e.opposite1]);
        Vec2 normal(-(b->y - a->y), b->x - a->x);
        normal = glm::normalize(normal);
        if (opposite && glm::dot(*opposite - *a, normal) < 0.0f) normal = -normal;
        // Clip to the film; map the clipped film ends back to 3D edge parameters (a film point on the
        // projected segment corresponds to one point of the 3D edge: perspective is a projective map).
        float t0 = 0.0f, t1 = 1.0f;
        if (!clipToFilm(*a, *b, float(camera.width()), float(camera.height()), t0, t1)) continue;
        Projected p{i, glm::mix(*a, *b, t0), glm::mix(*a, *b, t1), 0.0f, 0.0f, normal};
        // Film parameter t ↔ 3D parameter: depth-weighted (perspective-correct) interpolation.
        auto edgeParameter = [&](float t) {
            const float za = glm::dot(a3 - eye, camera.forward()), zb = glm::dot(b3 - eye, camera.forward());
            const float s = t * za / ((1.0f - t) * zb + t * za);
            return ua + s * (ub - ua);
        };
        p.ua = edgeParameter(t0);
        p.ub = edgeParameter(t1);
        silhouettes_.push_back(p);
        lengths.push_back(glm::length(p.b - p.a));
    }
    distribution_ = Distribution1D(lengths);
}

std::optional<SilhouetteSample> SilhouetteSampler::sample(float u0, float u1) const {
    if (empty()) return std::nullopt;
    const size_t k = distribution_.sample(u0);
    const Projected& p = silhouettes_[k];
    const Vec2 film = glm::mix(p.a, p.b, u1);
    // Perspective-correct edge parameter of the film point (same map as the constructor's).
    const TriangleMesh& mesh = scene_.shapes[edges_[p.edge].shape].mesh;
    const Vec3 xa = glm::mix(mesh.positions[edges_[p.edge].v0], mesh.positions[edges_[p.edge].v1], p.ua);
    const Vec3 xb = glm::mix(mesh.positions[edges_[p.edge].v0], mesh.positions[edges_[p.edge].v1], p.ub);
    const float za = glm::dot(xa - camera_.eye(), camera_.forward()),
                zb = glm::dot(xb - camera_.eye(), camera_.forward());
    const float s = u1 * za / ((1.0f - u1) * zb + u1 * za);
    const float length = glm::length(p.b - p.a);
    return SilhouetteSample{p.edge, p.ua + s * (p.ub - p.ua), film, p.occluderSide,
                            float(distribution_.probability(k) / double(length))};
}

}  // namespace psdr
