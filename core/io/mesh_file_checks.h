// Checks a mesh file before OpenMesh reads it, for what OpenMesh's readers get wrong (crashes,
// endless loops, runaway allocations, quietly misread values). Each throws psdr::Error naming
// the file and the line or element. Used by readMeshFile (core/io/mesh_io.h).
#pragma once
#include <filesystem>

namespace psdr {

void checkObjFile(const std::filesystem::path& path);
void checkOffFile(const std::filesystem::path& path);
void checkPlyFile(const std::filesystem::path& path);
void checkStlFile(const std::filesystem::path& path);

}  // namespace psdr
