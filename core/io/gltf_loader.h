// Whole-scene glTF 2.0 input (.gltf/.glb) through tinygltf: the first perspective camera, every
// mesh primitive with its node transform, baseColor factor/texture as diffuse albedo, and
// emissiveFactor × KHR_materials_emissive_strength as one-sided Lambertian area emitters.
#pragma once
#include <filesystem>
#include <psdr/core/mesh.h>
#include <psdr/core/scene.h>

namespace psdr {

struct GltfLoadOptions {
    int height = 256;  // film height; width follows the camera's aspect ratio
};

Scene loadGltfScene(const std::filesystem::path& path, const GltfLoadOptions& options = {});

// All primitives of the default scene as one mesh (node transforms applied), for "mesh" shapes.
TriangleMesh readGltfMesh(const std::filesystem::path& path);

}  // namespace psdr
