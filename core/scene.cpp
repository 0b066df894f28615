#include <psdr/core/scene.h>

#include <psdr/core/error.h>

namespace psdr {

void Scene::updateGeometry() {
    bounds_ = Bounds();
    for (Shape& shape : shapes) {
        shape.mesh.updateWorldPositions();
        checkWorldPositions(shape.mesh.positions, source, "shapes." + shape.name);
        for (const Vec3& p : shape.mesh.positions) bounds_.extend(p);
    }
}

void Scene::finalize() {
    if (cameras.empty()) fail(source, "camera", "the scene has no camera");
    if (shapes.empty() && !envmap) fail(source, "shapes", "the scene is empty (no shapes)");
    if (emitters.empty() && !envmap)
        fail(source, "", "the scene has no emitter (add an emitter to a shape or an envmap)");
    for (size_t c = 0; c < cameras.size(); ++c) {
        const std::string field = "cameras[" + std::to_string(c) + "]";
        if (const std::string problem = coordinateProblem(cameras[c].eye()); !problem.empty())
            fail(source, field, "the eye " + problem);
        if (!isFinite(cameras[c].forward()) || !isFinite(cameras[c].up()))
            fail(source, field, "the view direction is not finite (a singular camera transform?)");
    }

    shapeTriangleOffset_.clear();
    triangleShape_.clear();
    for (uint32_t s = 0; s < shapes.size(); ++s) {
        const TriangleMesh& mesh = shapes[s].mesh;
        if (mesh.triangles.empty()) fail(source, "shapes." + shapes[s].name, "mesh has no triangles");
        for (const glm::uvec3& t : mesh.triangles)
            if (t.x >= mesh.objectPositions.size() || t.y >= mesh.objectPositions.size() ||
                t.z >= mesh.objectPositions.size())
                fail(source, "shapes." + shapes[s].name, "triangle index out of range");
        shapeTriangleOffset_.push_back(uint32_t(triangleShape_.size()));
        triangleShape_.insert(triangleShape_.end(), mesh.triangles.size(), s);
    }
    updateGeometry();

    for (const AreaEmitter& e : emitters) {
        double area = 0.0;
        const TriangleMesh& mesh = shapes[e.mesh].mesh;
        for (size_t t = 0; t < mesh.triangleCount(); ++t) area += mesh.area(t);
        if (!(area > 0.0)) fail(source, "shapes." + shapes[e.mesh].name + ".emitter", "emitter has zero area");
    }
}

int Scene::findMaterial(const std::string& name) const {
    for (size_t i = 0; i < materials.size(); ++i)
        if (materials[i].name == name) return int(i);
    return -1;
}

int Scene::findShape(const std::string& name) const {
    for (size_t i = 0; i < shapes.size(); ++i)
        if (shapes[i].name == name) return int(i);
    return -1;
}

}  // namespace psdr
