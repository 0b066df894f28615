// The paper-analogue benchmark scenes (docs/bench-scenes.md). Each generator writes scene.json,
// bench.json and the scene's meshes and images into its own, empty folder.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace psdr::paper_scenes {

struct SceneFolder {
    std::filesystem::path path;    // where the scene's files go
    std::filesystem::path assets;  // data/assets, for the meshes and maps that are copied
};

struct PaperScene {
    std::string name;
    void (*write)(const SceneFolder& folder);
};

const std::vector<PaperScene>& paperScenes();

// SOURCES.md for the whole folder: where every copied or derived file comes from.
std::string paperScenesSources();

}  // namespace psdr::paper_scenes
