#include "apps/cli_support.h"

#include <filesystem>
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/resources.h"

namespace psdr::cli {

void checkOutputPath(const std::string& path, const std::string& option, bool image) {
    const std::filesystem::path p(path);
    if (image) {
        const std::string ext = p.extension().string();
        if (ext != ".exr" && ext != ".png" && ext != ".jpg")
            fail(path, option, "unsupported image format '" + ext + "' (use .exr or .png)");
    }
    const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
    if (!std::filesystem::is_directory(dir)) fail(path, option, "output directory does not exist");
}

RenderOptions renderOptions(const CommonArgs& args) {
    RenderOptions options;
    options.method = parseMethod(args.method);
    options.spp = args.spp;
    options.ris.candidates = args.candidates;
    options.ris.visibilityInTarget = args.targetVisibility;
    options.seed = args.seed;
    options.camera = args.camera;
    return options;
}

void writeStats(const CommonArgs& args, double secondsLoad, double secondsRender, uint64_t rays, int width, int height,
                const nlohmann::json& extra) {
    if (args.stats.empty()) return;
    nlohmann::json stats = {{"seconds_load", secondsLoad},
                            {"seconds_render", secondsRender},
                            {"seconds_per_frame", secondsRender},
                            {"frames", 1},
                            {"spp", args.spp},
                            {"method", args.method},
                            {"candidates", args.candidates},
                            {"rays", rays},
                            {"width", width},
                            {"height", height},
                            {"peak_rss_mb", peakRssMegabytes()}};
    stats.update(extra);
    writeTextFile(args.stats, stats.dump(2) + "\n");
}

}  // namespace psdr::cli
