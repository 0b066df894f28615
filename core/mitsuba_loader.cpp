#include "core/mitsuba_loader.h"

#include "core/error.h"

namespace psdr {

Scene loadMitsubaScene(const std::filesystem::path& path) { fail(path.string(), "", "Mitsuba XML scenes are not supported yet"); }

}  // namespace psdr
