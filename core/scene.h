// The scene model every layer reads: cameras, shapes (triangle meshes with a material and/or an
// area emitter), diffuse materials, and an optional environment emitter. Surface points are always
// (global triangle id, barycentrics); finalize() builds the id tables and checks the scene.
#pragma once
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>
#include <psdr/core/camera.h>
#include <psdr/core/emitter.h>
#include <psdr/core/envmap.h>
#include <psdr/core/material.h>
#include <psdr/core/mesh.h>

namespace psdr {

struct Shape {
    std::string name;
    TriangleMesh mesh;
    int material = -1;  // index into Scene::materials; -1: reflects nothing
    int emitter = -1;   // index into Scene::emitters; -1: emits nothing
};

// A global triangle id resolved to its shape and the triangle within it.
struct TriangleRef {
    uint32_t shape;
    uint32_t local;
};

struct Bounds {
    Vec3 lower{std::numeric_limits<float>::max()}, upper{-std::numeric_limits<float>::max()};
    void extend(const Vec3& p) {
        lower = glm::min(lower, p);
        upper = glm::max(upper, p);
    }
    Vec3 centre() const { return 0.5f * (lower + upper); }
    float radius() const { return 0.5f * glm::length(upper - lower); }
};

class Scene {
public:
    std::string source;  // file the scene came from (named in error messages)
    std::vector<Camera> cameras;
    std::vector<Shape> shapes;
    std::vector<DiffuseMaterial> materials;
    std::vector<AreaEmitter> emitters;
    std::shared_ptr<EnvironmentMap> envmap;

    // Recomputes world positions and the derived tables; throws psdr::Error on an unusable
    // scene (no camera, no shapes, no emitter, degenerate emitters, non-finite vertices).
    void finalize();
    // Recomputes what depends on world positions after vertices or transforms changed.
    void updateGeometry();

    uint32_t triangleCount() const { return uint32_t(triangleShape_.size()); }
    TriangleRef locate(uint32_t triangle) const {
        const uint32_t s = triangleShape_[triangle];
        return {s, triangle - shapeTriangleOffset_[s]};
    }
    uint32_t globalTriangle(uint32_t shape, uint32_t local) const { return shapeTriangleOffset_[shape] + local; }
    const Bounds& bounds() const { return bounds_; }

    int findMaterial(const std::string& name) const;
    int findShape(const std::string& name) const;

private:
    std::vector<uint32_t> shapeTriangleOffset_, triangleShape_;
    Bounds bounds_;
};

}  // namespace psdr
