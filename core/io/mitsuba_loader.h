// Mitsuba 3 XML scenes (the subset differentiable-rendering users have): sensors, shapes,
// diffuse BSDFs, area/envmap/constant emitters, with Mitsuba's own conventions mapped onto ours.
// See docs/mitsuba.md.
#pragma once
#include <filesystem>
#include <psdr/core/io/scene_loader.h>

namespace psdr {

Scene loadMitsubaScene(const std::filesystem::path& path, const SceneLoadOptions& options = {});

}  // namespace psdr
