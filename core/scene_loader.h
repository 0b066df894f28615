// Loading a scene from disk: scene JSON version 1 (docs/scene-format.md), a whole glTF file or a
// Mitsuba 3 XML file (docs/mitsuba.md), chosen by extension. The result is finalized and ready to
// render.
#pragma once
#include <filesystem>
#include "core/scene.h"

namespace psdr {

Scene loadScene(const std::filesystem::path& path);
Scene loadSceneJson(const std::filesystem::path& path);

}  // namespace psdr
