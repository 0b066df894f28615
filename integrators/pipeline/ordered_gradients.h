#pragma once
#include <utility>
#include <vector>
#include <psdr/ad/ad.h>

namespace psdr {

// dL/dθ summed in an order that does not depend on the thread count, so gradients are
// bit-identical at any number of threads: the paths of one sampling tile (visited by one thread,
// in a fixed order) are summed in double into that thread's dense scratch buffer; when the thread
// moves on to another tile, the tile's non-zero sums move into the tile's own sparse list, and the
// lists are added up in tile order at the end. The boundary terms use it with their sample chunks
// as tiles. Memory: one dense buffer per thread plus about one
// entry per (tile, parameter read in it).
class TileOrderedGradients {
public:
    TileOrderedGradients(size_t params, size_t tiles, size_t threads) : tiles_(tiles), slots_(threads) {
        for (Slot& slot : slots_) slot.sums.assign(params, 0.0);
    }

    void add(size_t thread, size_t tile, ad::ParamIndex i, double g) {
        Slot& slot = slots_[thread];
        if (slot.tile != tile) flush(slot, tile);
        if (slot.sums[i] == 0.0) slot.touched.push_back(i);  // a repeat after an exact 0 is harmless
        slot.sums[i] += g;
    }

    // Call once, after every add: total = Σ over tiles in tile order.
    void reduce(std::vector<double>& total) {
        for (Slot& slot : slots_) flush(slot, kNone);
        for (const auto& entries : tiles_)
            for (const auto& [i, g] : entries) total[i] += g;
    }

private:
    static constexpr size_t kNone = ~size_t(0);
    struct alignas(64) Slot {
        std::vector<double> sums;
        std::vector<ad::ParamIndex> touched;
        size_t tile = kNone;
    };

    void flush(Slot& slot, size_t nextTile) {
        if (slot.tile != kNone)
            for (const ad::ParamIndex i : slot.touched)
                if (slot.sums[i] != 0.0) {
                    tiles_[slot.tile].emplace_back(i, slot.sums[i]);
                    slot.sums[i] = 0.0;
                }
        slot.touched.clear();
        slot.tile = nextTile;
    }

    std::vector<std::vector<std::pair<ad::ParamIndex, double>>> tiles_;  // each written by one thread
    std::vector<Slot> slots_;
};

}  // namespace psdr
