#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace psdr {

Progress::Progress(std::string label, size_t total)
    : label_(std::move(label)), total_(total), enabled_(::isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
    if (drawn_) {
        done_ = total_;
        draw();
        std::fputc('\n', stderr);
    }
}

void Progress::advance(size_t steps) {
    done_ += steps;
    if (!enabled_) return;
    const double t = timer_.seconds();
    if (t < 1.0 || t - lastDraw_ < 0.1) return;
    lastDraw_ = t;
    draw();
}

void Progress::draw() {
    const double fraction = total_ ? double(done_) / double(total_) : 1.0;
    const int width = 30, filled = int(fraction * width);
    const double t = timer_.seconds();
    const double eta = fraction > 0.0 ? t * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%  %.1fs elapsed, %.1fs left ", label_.c_str(), filled,
                 "##############################", width - filled, "", int(fraction * 100.0), t, eta);
    std::fflush(stderr);
    drawn_ = true;
}

}  // namespace psdr
