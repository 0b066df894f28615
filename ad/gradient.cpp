// Gradient buffers: resize, clear and the once-per-iteration reduction.
#include <psdr/ad/gradient.h>

#include <algorithm>
#include <stdexcept>

namespace psdr::ad {

void GradientBuffer::resize(std::size_t params) {
    if (params >= kNoParam) throw std::length_error("GradientBuffer: too many parameters");
    data_.assign(params, 0.0);
}

std::size_t GradientBuffer::count_nonzero() const {
    return std::size_t(std::count_if(data_.begin(), data_.end(), [](double g) { return g != 0.0; }));
}

void GradientBuffer::accumulate_into(std::span<double> total) const {
    for (std::size_t i = 0; i < data_.size(); ++i) total[i] += data_[i];
}

void GradientBuffer::clear() { std::fill(data_.begin(), data_.end(), 0.0); }

ThreadGradients::ThreadGradients(std::size_t threads, std::size_t params)
    : buffers_(std::max<std::size_t>(threads, 1)), params_(params) {
    for (GradientBuffer& b : buffers_) b.resize(params);
}

void ThreadGradients::reduce(std::span<double> total) {
    if (total.size() < params_) throw std::length_error("ThreadGradients::reduce: total too short");
    std::fill(total.begin(), total.begin() + params_, 0.0);
    for (GradientBuffer& b : buffers_) {
        b.accumulate_into(total);
        b.clear();
    }
}

}  // namespace psdr::ad
