// Running the psdr-restir binary from a test: exit code and stderr of one command line.
// The including test defines PSDR_CLI (the binary's path, set by CMake).
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "test_scene.h"

namespace psdr::test {

struct CommandResult {
    int exitCode;
    std::string stderrText;
};

inline CommandResult runCli(const std::string& cli, const std::string& arguments, const TempDir& dir) {
    const std::string errFile = (dir.path() / "stderr.txt").string();
    const int status = std::system((cli + " " + arguments + " >/dev/null 2>" + errFile).c_str());
    std::ifstream err(errFile);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
            std::string((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>())};
}

// The CLI tests' good scene: a floor under a small light that faces it, 8 × 6 pixels.
inline const char* const kCliScene = R"({
  "camera": {"eye": [0,0,3], "target": [0,0,0], "up": [0,1,0], "fov_y_deg": 40, "width": 8, "height": 6},
  "materials": {"white": {"type": "diffuse", "albedo": [0.8,0.8,0.8]}},
  "shapes": [
    {"name": "floor", "type": "rectangle", "size": [2,2], "material": "white"},
    {"name": "light", "type": "rectangle", "size": [0.5,0.5], "emitter": {"radiance": [10,10,10]},
     "transform": {"translate": [0,0,1], "rotate": {"axis": [1,0,0], "angle_deg": 180}}}
  ]
})";

}  // namespace psdr::test
