#include <psdr/geometry/differentiable_geometry.h>

namespace psdr {

DifferentiableGeometry::DifferentiableGeometry(const Scene& scene, const ParameterSet& parameters) : scene_(&scene) {
    bindings_.resize(scene.shapes.size());
    for (uint32_t s = 0; s < scene.shapes.size(); ++s) {
        Binding& b = bindings_[s];
        b.vertices = parameters.base(ParameterKind::Vertices, int(s));
        b.translate = parameters.base(ParameterKind::Translate, int(s));
        b.rotate = parameters.base(ParameterKind::Rotate, int(s));
        b.scale = parameters.base(ParameterKind::Scale, int(s));
        b.displacement = parameters.base(ParameterKind::Displacement, int(s));
        b.active = b.vertices != ad::kNoParam || b.translate != ad::kNoParam || b.rotate != ad::kNoParam ||
                   b.scale != ad::kNoParam || b.displacement != ad::kNoParam;
        const Mat4 m = scene.shapes[s].mesh.transform.toWorld();
        b.linear = Mat3(m);
        b.offset = Vec3(m[3]);
    }
}

}  // namespace psdr
