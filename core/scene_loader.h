// Loading a scene from disk: scene JSON version 1 (docs/scene-format.md) or a whole glTF file,
// chosen by extension. The result is finalized and ready to render.
#pragma once
#include <filesystem>
#include "core/scene.h"

namespace psdr {

Scene loadScene(const std::filesystem::path& path);
Scene loadSceneJson(const std::filesystem::path& path);

}  // namespace psdr
