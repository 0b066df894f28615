// Image losses of the optimisation contract and their gradients ∂L/∂I: L2 = mean of w·(I − T)²
// and L1 = mean of w·|I − T| over pixels and channels, with optional per-pixel weights w.
#pragma once
#include <string>
#include <psdr/core/image.h>

namespace psdr {

enum class LossType { L1, L2 };
LossType parseLoss(const std::string& name);  // "l1" | "l2"

struct LossResult {
    double value = 0.0;
    Image gradient;  // ∂L/∂I, same size as the image
};

// `weights` may be empty (all 1) or one grey value per pixel (its first channel is used).
LossResult evaluateLoss(LossType type, const Image& image, const Image& target, const Image& weights = Image());

}  // namespace psdr
