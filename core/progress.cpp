#include <psdr/core/progress.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace psdr {
namespace {

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::atomic<ProgressLog*> gActiveLog{nullptr};

// "12.3 s", "4 min 05 s", "2 h 03 min".
std::string duration(double seconds) {
    char text[32];
    if (seconds < 60.0) std::snprintf(text, sizeof(text), "%.1f s", seconds);
    else if (seconds < 3600.0)
        std::snprintf(text, sizeof(text), "%d min %02d s", int(seconds / 60.0), int(seconds) % 60);
    else
        std::snprintf(text, sizeof(text), "%d h %02d min", int(seconds / 3600.0), int(seconds / 60.0) % 60);
    return text;
}

}  // namespace

double progressLogInterval() {
    if (const char* text = std::getenv("PSDR_PROGRESS_INTERVAL")) {
        char* end = nullptr;
        const double seconds = std::strtod(text, &end);
        if (end != text && *end == '\0' && seconds > 0.0 && seconds < 1e6) return seconds;
    }
    return 5.0;
}

ProgressLog::ProgressLog(std::string label, size_t units, std::string unitName, int passesPerUnit, bool clock)
    : label_(std::move(label)),
      unitName_(std::move(unitName)),
      units_(std::max<size_t>(units, 1)),
      passesPerUnit_(std::max(passesPerUnit, 1)),
      clock_(clock),
      previous_(gActiveLog.exchange(this)) {
    if (!stderrIsTerminal()) thread_ = std::thread([this] { run(); });
}

ProgressLog::~ProgressLog() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    gActiveLog.store(previous_);
}

ProgressLog* ProgressLog::active() { return gActiveLog.load(); }

void ProgressLog::unitDone() {
    const std::lock_guard lock(mutex_);
    unitsDone_ = std::min(unitsDone_ + 1, units_);
    passesDone_ = 0;
    passFraction_ = 0.0;
}

void ProgressLog::passProgress(double fraction, bool finished) {
    const std::lock_guard lock(mutex_);
    if (finished) {
        passesDone_ = std::min(passesDone_ + 1, passesPerUnit_);
        passFraction_ = 0.0;
    } else {
        passFraction_ = std::clamp(fraction, 0.0, 1.0);
    }
}

double ProgressLog::fraction() const {
    const std::lock_guard lock(mutex_);
    const double unit = std::min(1.0, (double(passesDone_) + passFraction_) / double(passesPerUnit_));
    return std::min(1.0, (double(unitsDone_) + unit) / double(units_));
}

double ProgressLog::secondsLeft() const {
    const double f = fraction();
    return f > 0.0 ? timer_.seconds() * (1.0 - f) / f : -1.0;
}

std::string ProgressLog::finishClock(double secondsLeft) {
    const std::time_t end = std::time(nullptr) + std::time_t(secondsLeft + 0.5);
    std::tm local{};
    localtime_r(&end, &local);
    char text[48];
    std::strftime(text, sizeof(text), "%H:%M:%S %Z", &local);
    return text;
}

std::string ProgressLog::line() const {
    const double f = fraction(), left = secondsLeft();
    size_t done = 0;
    {
        const std::lock_guard lock(mutex_);
        done = unitsDone_;
    }
    std::string text = "psdr-restir " + label_ + ": " + std::to_string(int(f * 100.0)) + "%";
    if (units_ > 1)
        text +=
            " (" + unitName_ + " " + std::to_string(std::min(done + 1, units_)) + " of " + std::to_string(units_) + ")";
    text += ", " + duration(timer_.seconds()) + " elapsed";
    if (left >= 0.0) {
        text += ", about " + duration(left) + " left";
        if (clock_) text += ", ends about " + finishClock(left);
    }
    return text;
}

void ProgressLog::run() {
    const double interval = progressLogInterval();
    std::unique_lock lock(mutex_);
    while (!stop_) {
        // The next multiple of the interval: the first line once the work has taken that long.
        const double now = timer_.seconds(), next = (std::floor(now / interval) + 1.0) * interval;
        wake_.wait_for(lock, std::chrono::duration<double>(next - now), [this] { return stop_; });
        if (stop_) break;
        lock.unlock();
        std::fprintf(stderr, "%s\n", line().c_str());
        lock.lock();
    }
}

Progress::Progress(std::string label, size_t total)
    : label_(std::move(label)), total_(total), terminal_(stderrIsTerminal()), logInterval_(progressLogInterval()) {}

Progress::~Progress() {
    if (total_ > 0 && !terminal_)
        if (ProgressLog* log = ProgressLog::active()) log->passProgress(1.0, true);
    if (drawn_) {
        done_ = total_;
        draw();
        std::fputc('\n', stderr);
    }
}

void Progress::advance(size_t steps) {
    done_ += steps;
    const double t = timer_.seconds();
    if (!terminal_) {
        const double fraction = total_ ? double(done_) / double(total_) : 1.0;
        if (ProgressLog* log = ProgressLog::active()) {
            log->passProgress(fraction, false);
        } else if (t >= lastLog_ + logInterval_) {
            // A pass outside any command's log (rendering an optimisation's targets): its own lines.
            lastLog_ = std::floor(t / logInterval_) * logInterval_;
            const double left = fraction > 0.0 ? t * (1.0 - fraction) / fraction : 0.0;
            std::fprintf(stderr, "psdr-restir %s: %d%%, %s elapsed, about %s left\n", label_.c_str(),
                         int(fraction * 100.0), duration(t).c_str(), duration(left).c_str());
        }
        return;
    }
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
