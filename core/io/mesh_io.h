// Reading triangle meshes from files: .obj/.ply/.off/.stl through OpenMesh, .gltf/.glb through
// tinygltf (all primitives of the default scene merged, node transforms applied).
#pragma once
#include <filesystem>
#include <psdr/core/mesh.h>

namespace psdr {

// Object-space mesh with per-corner uvs/normals when the file has them. Throws psdr::Error
// naming the file on a missing file, an unreadable or empty mesh, or non-finite coordinates.
TriangleMesh readMeshFile(const std::filesystem::path& path);

}  // namespace psdr
