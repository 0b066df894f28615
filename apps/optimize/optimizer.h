// First-order updates of a flat parameter vector: Adam (Kingma & Ba 2015, with bias correction)
// or plain gradient descent, with a learning rate and box bounds per scalar. A non-finite gradient
// entry is never applied: that scalar and its moments stay as they are, and the entry is counted.
#pragma once
#include <cstdint>
#include <span>
#include <vector>
#include <psdr/apps/optimize/optimization_config.h>

namespace psdr {

// Everything an update depends on besides the gradient (saved in checkpoints).
struct OptimizerState {
    std::vector<double> m, v;  // Adam's first and second moments, per scalar
    uint64_t step = 0;         // updates taken (Adam's bias correction)
};

class Optimizer {
public:
    Optimizer(const OptimizerConfig& config, std::vector<double> learningRates, std::vector<float> lower,
              std::vector<float> upper);

    // θ ← clamp(θ − Δ(g)) with every learning rate multiplied by lrScale; returns the number of
    // non-finite gradient entries skipped.
    size_t step(std::span<float> theta, std::span<const double> gradient, double lrScale);

    const OptimizerState& state() const { return state_; }
    void setState(OptimizerState state);  // throws psdr::Error when the sizes do not match

private:
    OptimizerConfig config_;
    std::vector<double> learningRates_;
    std::vector<float> lower_, upper_;
    OptimizerState state_;
};

}  // namespace psdr
