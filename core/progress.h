// A progress bar on stderr, shown only when stderr is a terminal and the work has already taken
// about a second (short jobs and logs stay clean).
#pragma once
#include <cstddef>
#include <string>
#include "core/resources.h"

namespace psdr {

class Progress {
public:
    Progress(std::string label, size_t total);
    ~Progress();  // finishes the line if anything was drawn
    void advance(size_t steps = 1);

private:
    void draw();
    std::string label_;
    size_t total_, done_ = 0;
    Timer timer_;
    double lastDraw_ = 0.0;
    bool enabled_, drawn_ = false;
};

}  // namespace psdr
