// Loading a scene from disk: scene JSON version 1 (docs/scene-format.md), a whole glTF file or a
// Mitsuba 3 XML file (docs/mitsuba.md), chosen by extension. The result is finalized and ready to
// render.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <psdr/core/scene.h>

namespace psdr {

// What the command line changes in a scene as it loads it (render, grad and optimize
// --resolution and -D name=value).
struct SceneLoadOptions {
    // Values of the Mitsuba XML <default> parameters (each name must be declared by the file, by a
    // <default> or a $name it uses); refused for other formats.
    std::map<std::string, std::string> defines;
    // Film size of every camera. The field of view is kept: the vertical one for JSON and glTF,
    // the one along fov_axis for Mitsuba, as Mitsuba itself does for another film size.
    std::optional<glm::ivec2> resolution;
};

Scene loadScene(const std::filesystem::path& path, const SceneLoadOptions& options = {});
// Whether loadScene reads `path` as Mitsuba XML (a .xml file, in any case).
bool isMitsubaScene(const std::filesystem::path& path);
Scene loadSceneJson(const std::filesystem::path& path);
// Scene JSON held in memory (docs/scene-format.md). Relative file names in it (meshes, textures)
// are taken from `directory`; errors name the scene "<in-memory scene>".
Scene loadSceneJsonText(std::string_view json, const std::filesystem::path& directory = std::filesystem::current_path(),
                        const SceneLoadOptions& options = {});
inline const std::string kInMemoryScene = "<in-memory scene>";

}  // namespace psdr
