#include <psdr/core/parallel.h>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <mutex>
#include <vector>

namespace psdr {

struct ThreadLimit::Impl {
    std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
    if (threads > 0)
        impl_->control =
            std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
}

ThreadLimit::~ThreadLimit() = default;

void parallelForTiles(int width, int height, int tileSize, const std::function<void(const Tile&)>& body,
                      const std::function<void()>& onTileDone) {
    std::vector<Tile> tiles;
    for (int y = 0; y < height; y += tileSize)
        for (int x = 0; x < width; x += tileSize)
            tiles.push_back({x, y, std::min(x + tileSize, width), std::min(y + tileSize, height)});
    std::mutex doneMutex;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            body(tiles[i]);
            if (onTileDone) {
                std::lock_guard lock(doneMutex);
                onTileDone();
            }
        }
    });
}

void parallelFor(size_t count, const std::function<void(size_t, size_t)>& body) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count),
                      [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
}

}  // namespace psdr
