#include <psdr/core/distribution.h>

#include <algorithm>

namespace psdr {

Distribution1D::Distribution1D(std::span<const float> weights)
    : weights_(weights.begin(), weights.end()), cdf_(weights.size() + 1, 0.0) {
    for (size_t i = 0; i < weights_.size(); ++i) {
        weights_[i] = std::max(0.0, weights_[i]);
        cdf_[i + 1] = cdf_[i] + weights_[i];
    }
    total_ = cdf_.back();
}

size_t Distribution1D::sample(float u, float* remapped) const {
    const double target = double(u) * total_;
    // First i with cdf_[i+1] > target, skipping zero-weight cells.
    size_t i = size_t(std::upper_bound(cdf_.begin() + 1, cdf_.end(), target) - (cdf_.begin() + 1));
    i = std::min(i, weights_.size() - 1);
    while (weights_[i] <= 0.0 && i > 0) --i;  // u ≈ 1 rounding past the last positive cell
    if (remapped) {
        const float r = float((target - cdf_[i]) / weights_[i]);
        *remapped = std::clamp(r, 0.0f, 0x1.fffffep-1f);
    }
    return i;
}

Distribution2D::Distribution2D(std::span<const float> weights, int width, int height) : width_(width), height_(height) {
    std::vector<float> rowSums(height);
    rows_.reserve(height);
    for (int y = 0; y < height; ++y) {
        rows_.emplace_back(weights.subspan(size_t(y) * width, width));
        rowSums[y] = float(rows_.back().total());
    }
    marginal_ = Distribution1D(rowSums);
}

Vec2 Distribution2D::sample(Vec2 u, float* pdf) const {
    float uy, ux;
    const size_t y = marginal_.sample(u.y, &uy);
    const size_t x = rows_[y].sample(u.x, &ux);
    if (pdf) *pdf = marginal_.probability(y) * rows_[y].probability(x) * float(width_) * float(height_);
    return Vec2((float(x) + ux) / float(width_), (float(y) + uy) / float(height_));
}

float Distribution2D::pdf(Vec2 uv) const {
    const int x = std::clamp(int(uv.x * float(width_)), 0, width_ - 1);
    const int y = std::clamp(int(uv.y * float(height_)), 0, height_ - 1);
    if (rows_[y].empty()) return 0.0f;
    return marginal_.probability(y) * rows_[y].probability(x) * float(width_) * float(height_);
}

}  // namespace psdr
