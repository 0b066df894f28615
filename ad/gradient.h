// Gradient accumulation: one dense double buffer per thread, indexed by ParamIndex, reduced once
// per iteration. The hot add is a single double add (no bookkeeping, no atomics).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <psdr/ad/param.h>

namespace psdr::ad {

// alignas(64): neighbouring buffers in a per-thread array never share a cache line.
class alignas(64) GradientBuffer {
public:
    GradientBuffer() = default;
    explicit GradientBuffer(std::size_t params) { resize(params); }

    void resize(std::size_t params);
    std::size_t size() const { return data_.size(); }

    void add(ParamIndex i, double g) { data_[i] += g; }
    double* data() { return data_.data(); }
    double operator[](ParamIndex i) const { return data_[i]; }
    std::span<const double> values() const { return data_; }
    std::size_t count_nonzero() const;

    // total[i] += this[i].
    void accumulate_into(std::span<double> total) const;
    // Zeroes every entry; keeps the storage (no allocation in the next iteration).
    void clear();

private:
    std::vector<double> data_;
};

// A fixed array of buffers, one per worker slot (e.g. tbb::this_task_arena::current_thread_index()).
// tbb::enumerable_thread_specific<GradientBuffer> works as well; this class needs no TBB.
class ThreadGradients {
public:
    ThreadGradients(std::size_t threads, std::size_t params);

    GradientBuffer& local(std::size_t slot) { return buffers_[slot]; }
    std::size_t slots() const { return buffers_.size(); }
    std::size_t params() const { return params_; }

    // total = sum of all slots (total must hold params() entries); then clears every slot.
    void reduce(std::span<double> total);

private:
    std::vector<GradientBuffer> buffers_;
    std::size_t params_;
};

}  // namespace psdr::ad
