// Progress on stderr. On a terminal: a bar per pass, drawn once the pass has taken about a second
// (short jobs stay clean). In a log (stderr not a terminal): one line at most every few seconds,
// the first once the work has taken that long, with the percentage, the time elapsed and an
// estimate of the time left, for the whole command when a ProgressLog is running, else per pass.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>
#include <psdr/core/resources.h>

namespace psdr {

// Seconds between two progress lines in a log: 5, or PSDR_PROGRESS_INTERVAL (an internal hook
// for the tests; a positive number of seconds).
double progressLogInterval();

// The progress of a whole command in `units` steps (frames, iterations), for logs: while alive,
// and only when stderr is not a terminal, a thread prints "psdr-restir LABEL: 40% (frame 2 of 5),
// 12.3 s elapsed, about 18.4 s left" every progressLogInterval() (with `clock`, also the clock
// time the work should end). The passes of the current unit (Progress, below) move it between
// units; `passesPerUnit` is how many a unit has.
class ProgressLog {
public:
    ProgressLog(std::string label, size_t units, std::string unitName, int passesPerUnit = 1, bool clock = false);
    ~ProgressLog();
    ProgressLog(const ProgressLog&) = delete;
    ProgressLog& operator=(const ProgressLog&) = delete;

    void unitDone();
    // Fraction of the work done, and the estimated seconds left (negative while unknown).
    double fraction() const;
    double secondsLeft() const;
    // "about 01:02:03 UTC": the clock time the work should end at this pace.
    static std::string finishClock(double secondsLeft);

    // The log the passes report to (the newest alive), or null.
    static ProgressLog* active();
    // From the current pass: `fraction` of it is done; `finished` once it is.
    void passProgress(double fraction, bool finished);

private:
    void run();
    std::string line() const;

    std::string label_, unitName_;
    size_t units_, unitsDone_ = 0;
    int passesPerUnit_, passesDone_ = 0;
    double passFraction_ = 0.0;
    bool clock_;
    Timer timer_;
    ProgressLog* previous_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false;
    std::thread thread_;
};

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
    bool terminal_, drawn_ = false;
    double logInterval_, lastLog_ = 0.0;  // a pass outside any ProgressLog, in a log
};

}  // namespace psdr
