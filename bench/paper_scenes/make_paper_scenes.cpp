// psdr-make-scenes OUTDIR [--assets DIR]: writes the paper-analogue benchmark scenes
// (docs/bench-scenes.md) into OUTDIR/<scene>/, replacing what was there. The output depends only
// on this program and its inputs, so running it twice gives byte-identical files.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include "paper_scenes.h"
#include "reproducible_output.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    fs::path out, assets = PSDR_ASSET_DATA_DIR;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--assets" && i + 1 < argc) assets = argv[++i];
        else if (out.empty() && arg[0] != '-')
            out = arg;
        else {
            std::fprintf(stderr, "usage: psdr-make-scenes OUTDIR [--assets DIR]\n");
            return 2;
        }
    }
    if (out.empty()) {
        std::fprintf(stderr, "usage: psdr-make-scenes OUTDIR [--assets DIR]\n");
        return 2;
    }
    try {
        fs::create_directories(out);
        for (const psdr::paper_scenes::PaperScene& scene : psdr::paper_scenes::paperScenes()) {
            const fs::path folder = out / scene.name;
            fs::remove_all(folder);  // no stale files from an earlier version of the scene
            fs::create_directories(folder);
            scene.write({folder, assets});
            std::printf("%s\n", folder.string().c_str());
        }
        psdr::writeTextFile(out / "SOURCES.md", psdr::paper_scenes::paperScenesSources());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psdr-make-scenes: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
