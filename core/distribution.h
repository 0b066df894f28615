// Piecewise-constant distributions for importance sampling (emitter triangles by power, envmap
// texels by luminance). Sampling inverts the CDF by binary search.
#pragma once
#include <span>
#include <vector>
#include <psdr/core/math.h>

namespace psdr {

class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(std::span<const float> weights);

    size_t size() const { return weights_.size(); }
    double total() const { return total_; }
    bool empty() const { return total_ <= 0.0; }

    // Discrete sample: index with probability weight/total; u is remapped to [0,1) in the cell.
    // The distribution must not be empty().
    size_t sample(float u, float* remapped = nullptr) const;
    float probability(size_t i) const { return float(weights_[i] / total_); }

private:
    std::vector<double> weights_, cdf_;  // cdf_[i] = sum of weights before i (size n+1)
    double total_ = 0.0;
};

// Density over [0,1]^2 proportional to a W x H grid of weights (row-major, row 0 at v in [0,1/H)).
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(std::span<const float> weights, int width, int height);

    bool empty() const { return marginal_.empty(); }
    // Returns (u, v) in [0,1)^2 and its density with respect to du dv.
    Vec2 sample(Vec2 u, float* pdf) const;
    float pdf(Vec2 uv) const;

private:
    int width_ = 0, height_ = 0;
    std::vector<Distribution1D> rows_;
    Distribution1D marginal_;
};

}  // namespace psdr
