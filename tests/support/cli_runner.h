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

}  // namespace psdr::test
