// Parallel loops over image tiles on oneTBB. Results never depend on the thread count because
// every random number is keyed by pixel and sample (core/rng.h), not by thread.
#pragma once
#include <functional>
#include <memory>

namespace psdr {

// Limits oneTBB to `threads` workers while alive (0 = all cores).
class ThreadLimit {
public:
    explicit ThreadLimit(int threads);
    ~ThreadLimit();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct Tile {
    int x0, y0, x1, y1;
};

// Calls body(tile) for tiles of `tileSize` pixels covering width x height, in parallel, and
// onTileDone() (serialised) after each, for progress reporting.
void parallelForTiles(int width, int height, int tileSize, const std::function<void(const Tile&)>& body,
                      const std::function<void()>& onTileDone = {});

// Calls body(begin, end) over [0, count) in parallel chunks.
void parallelFor(size_t count, const std::function<void(size_t, size_t)>& body);

}  // namespace psdr
