// The entry points the libFuzzer targets and their regression replay (tests/fuzz)
// share: the input bytes go into a file in a private temporary directory and one loader reads it.
// Rejecting bad input with psdr::Error is the expected outcome; anything else (another exception,
// a crash, a sanitizer report) is a bug.
#pragma once
#include <cstdint>
#include <span>
#include <string>

namespace psdr::fuzz {

enum class Loader {
    SceneJson,       // loadSceneJson on scene.json
    MitsubaXml,      // loadMitsubaScene on scene.xml
    Mesh,            // readMeshFile on mesh.ply/.off/.stl/.obj, the extension chosen from the content
    Gltf,            // loadGltfScene and readGltfMesh on scene.glb ("glTF" magic) or scene.gltf
    OptimizeConfig,  // readOptimizationConfig on config.json
};

// "scene_json", "mitsuba_xml", "mesh", "gltf", "optimize_config"; throws std::invalid_argument otherwise.
Loader parseLoader(const std::string& name);

// Runs the loader on the bytes; returns normally for success and for a psdr::Error.
void load(Loader loader, std::span<const uint8_t> data);

}  // namespace psdr::fuzz
