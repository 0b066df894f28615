// Material form (paper §3.3, docs/derivations.md §2): the spatial position of a material point
// (triangle id, barycentrics) as an AD function of the scene parameters,
// x(θ) = b0·v0(θ) + b1·v1(θ) + b2·v2(θ), with each vertex v(θ) = R(θ)·(S(θ)·p(θ)) + t(θ) built
// from whichever of object-space vertices, scale, rotation angle and translation are parameters.
// Unselected shapes are constants and record nothing on the tape.
#pragma once
#include <array>
#include <vector>
#include <glm/gtc/matrix_access.hpp>

#include <psdr/ad/ad.h>
#include <psdr/core/parameters.h>

namespace psdr {

class DifferentiableGeometry {
public:
    DifferentiableGeometry(const Scene& scene, const ParameterSet& parameters);

    // Whether any vertex of the shape depends on a parameter.
    bool isActive(uint32_t shape) const { return bindings_[shape].active; }

    template <class T>
    std::array<ad::Vec3<T>, 3> triangle(uint32_t globalTriangle) const {
        using namespace psdr::ad;
        const TriangleRef ref = scene_->locate(globalTriangle);
        const TriangleMesh& mesh = scene_->shapes[ref.shape].mesh;
        const glm::uvec3& t = mesh.triangles[ref.local];
        const Binding& b = bindings_[ref.shape];
        if (!ad::is_taped<T> || !b.active)
            return {ad::Vec3<T>(mesh.positions[t[0]]), ad::Vec3<T>(mesh.positions[t[1]]),
                    ad::Vec3<T>(mesh.positions[t[2]])};
        return {vertex<T>(mesh, b, t[0]), vertex<T>(mesh, b, t[1]), vertex<T>(mesh, b, t[2])};
    }

    // The position x(θ) of the material point (triangle, barycentrics (b1, b2)).
    template <class T>
    ad::Vec3<T> position(uint32_t globalTriangle, psdr::Vec2 bary) const {
        const std::array<ad::Vec3<T>, 3> v = triangle<T>(globalTriangle);
        return ad::barycentric(v[0], v[1], v[2], bary.x, bary.y);
    }

    // One vertex of a shape's mesh (edge end points of the boundary terms).
    template <class T>
    ad::Vec3<T> vertex(uint32_t shape, uint32_t index) const {
        const TriangleMesh& mesh = scene_->shapes[shape].mesh;
        const Binding& b = bindings_[shape];
        if (!ad::is_taped<T> || !b.active) return ad::Vec3<T>(mesh.positions[index]);
        return vertex<T>(mesh, b, index);
    }

private:
    struct Binding {
        bool active = false;
        ad::ParamIndex vertices = ad::kNoParam, translate = ad::kNoParam, rotate = ad::kNoParam, scale = ad::kNoParam,
                       displacement = ad::kNoParam;
        Mat3 linear{1.0f};  // the constant part when rotation and scale are not parameters
        psdr::Vec3 offset{0.0f};
    };

    // The object-space vertex: a parameter block of positions, or base + h·direction with the
    // displacement height h on the tape (base and direction fixed).
    template <class T>
    static ad::Vec3<T> objectVertex(const TriangleMesh& mesh, const Binding& b, uint32_t v) {
        if (b.displacement != ad::kNoParam) {
            const TriangleMesh::Displacement& d = *mesh.displacement;
            const T h = ad::gather_param<T>(d.heights.data(), ad::index_t<T>(v), b.displacement);
            return ad::Vec3<T>(d.base[v]) + ad::Vec3<T>(d.directions[v]) * h;
        }
        const float* object = reinterpret_cast<const float*>(mesh.objectPositions.data());
        return ad::gather_param_vec3<T>(object, ad::index_t<T>(3 * v), b.vertices);  // one leaf record
    }

    template <class T>
    ad::Vec3<T> vertex(const TriangleMesh& mesh, const Binding& b, uint32_t v) const {
        using namespace psdr::ad;
        ad::Vec3<T> p = objectVertex<T>(mesh, b, v);
        if (b.rotate == ad::kNoParam && b.scale == ad::kNoParam) {
            p = ad::Vec3<T>(dot(ad::Vec3<T>(glm::row(b.linear, 0)), p), dot(ad::Vec3<T>(glm::row(b.linear, 1)), p),
                            dot(ad::Vec3<T>(glm::row(b.linear, 2)), p));
        } else {
            const Transform& tr = mesh.transform;
            p = p * ad::param_vec3<T>(&tr.scale.x, b.scale);
            // Rodrigues: R·p = p cosθ + (a × p) sinθ + a (a·p)(1 − cosθ), θ in degrees on the tape.
            const T theta = ad::param<T>(tr.angleDegrees, b.rotate) * (kPi / 180.0f);
            const T c = cos(theta), s = sin(theta);
            const ad::Vec3<T> a(glm::normalize(tr.axis));
            p = p * c + cross(a, p) * s + a * (dot(a, p) * (1.0f - c));
        }
        if (b.translate == ad::kNoParam) return p + ad::Vec3<T>(b.offset);
        return p + ad::param_vec3<T>(&mesh.transform.translate.x, b.translate);
    }

    const Scene* scene_;
    std::vector<Binding> bindings_;
};

}  // namespace psdr
