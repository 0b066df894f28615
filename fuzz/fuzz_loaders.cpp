#include "fuzz/fuzz_loaders.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include <psdr/apps/optimize/optimization_config.h>
#include <psdr/core/error.h>
#include <psdr/core/io/gltf_loader.h>
#include <psdr/core/io/mesh_io.h>
#include <psdr/core/io/mitsuba_loader.h>
#include <psdr/core/io/scene_loader.h>

namespace psdr::fuzz {
namespace {

// One directory per process, removed at exit; inputs reference nothing inside it, so every
// relative file they name is missing (absolute names are tried as given). The process id is
// padded to a fixed width: paths of one length keep a seeded run's coverage, and so its
// exploration, the same from run to run (fuzz/run.sh).
const std::filesystem::path& scratchDirectory() {
    struct Scratch {
        std::filesystem::path path = std::filesystem::temp_directory_path() / paddedName(::getpid());
        static std::string paddedName(long pid) {
            const std::string digits = std::to_string(pid);
            return "psdr-fuzz-" + std::string(12 - std::min<size_t>(12, digits.size()), '0') + digits;
        }
        Scratch() { std::filesystem::create_directories(path); }
        ~Scratch() {
            std::error_code ignored;
            std::filesystem::remove_all(path, ignored);
        }
    };
    static const Scratch scratch;
    return scratch.path;
}

std::filesystem::path writeInput(const std::string& name, std::span<const uint8_t> data) {
    const std::filesystem::path path = scratchDirectory() / name;
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
    return path;
}

bool startsWith(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

// The mesh format a file's content suggests, so that seeds need no format byte: PLY and OFF by
// their magic words, ASCII STL by "solid", other text as OBJ, anything else as binary STL.
std::string meshExtension(std::span<const uint8_t> data) {
    const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
    if (startsWith(text, "ply")) return ".ply";
    const std::string_view firstLine = text.substr(0, text.find('\n'));
    if (firstLine.size() <= 8 && firstLine.find("OFF") != std::string_view::npos) return ".off";
    if (startsWith(text, "solid")) return ".stl";
    const std::string_view head = text.substr(0, 80);
    const bool printable = std::all_of(head.begin(), head.end(), [](char c) {
        return std::isprint(static_cast<unsigned char>(c)) || std::isspace(static_cast<unsigned char>(c));
    });
    return printable ? ".obj" : ".stl";
}

template <class Read>
void rejectingCleanly(const Read& read) {
    try {
        read();
    } catch (const psdr::Error&) {
        // The one-line rejection the contract asks for.
    }
}

}  // namespace

Loader parseLoader(const std::string& name) {
    if (name == "scene_json") return Loader::SceneJson;
    if (name == "mitsuba_xml") return Loader::MitsubaXml;
    if (name == "mesh") return Loader::Mesh;
    if (name == "gltf") return Loader::Gltf;
    if (name == "optimize_config") return Loader::OptimizeConfig;
    throw std::invalid_argument("unknown fuzz loader '" + name + "'");
}

void load(Loader loader, std::span<const uint8_t> data) {
    switch (loader) {
        case Loader::SceneJson: {
            const auto path = writeInput("scene.json", data);
            rejectingCleanly([&] { loadSceneJson(path); });
            return;
        }
        case Loader::MitsubaXml: {
            const auto path = writeInput("scene.xml", data);
            rejectingCleanly([&] { loadMitsubaScene(path); });
            return;
        }
        case Loader::Mesh: {
            const auto path = writeInput("mesh" + meshExtension(data), data);
            rejectingCleanly([&] { readMeshFile(path); });
            return;
        }
        case Loader::Gltf: {
            const bool binary = data.size() >= 4 && std::equal(data.begin(), data.begin() + 4, "glTF");
            const auto path = writeInput(binary ? "scene.glb" : "scene.gltf", data);
            rejectingCleanly([&] { loadGltfScene(path); });
            rejectingCleanly([&] { readGltfMesh(path); });
            return;
        }
        case Loader::OptimizeConfig: {
            const auto path = writeInput("config.json", data);
            rejectingCleanly([&] {
                // --resume compares a checkpoint's config with the new one: here an accepted config with itself.
                const OptimizationConfig config = readOptimizationConfig(path);
                if (fieldChangedForResume(config.json, config.json))
                    throw std::logic_error("a config differs from itself");
            });
            return;
        }
    }
}

}  // namespace psdr::fuzz
