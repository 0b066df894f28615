#include <psdr/apps/optimize/optimizer.h>

#include <algorithm>
#include <cmath>
#include <psdr/core/error.h>

namespace psdr {

Optimizer::Optimizer(const OptimizerConfig& config, std::vector<double> learningRates, std::vector<float> lower,
                     std::vector<float> upper)
    : config_(config), learningRates_(std::move(learningRates)), lower_(std::move(lower)), upper_(std::move(upper)) {
    state_.m.assign(learningRates_.size(), 0.0);
    state_.v.assign(learningRates_.size(), 0.0);
}

size_t Optimizer::step(std::span<float> theta, std::span<const double> gradient, double lrScale) {
    if (theta.size() != learningRates_.size() || gradient.size() != learningRates_.size())
        fail("", "optimizer", "parameter or gradient size differs from the optimiser's");
    ++state_.step;
    const double t = double(state_.step);
    const double correction1 = 1.0 - std::pow(config_.beta1, t), correction2 = 1.0 - std::pow(config_.beta2, t);
    size_t skipped = 0;
    for (size_t i = 0; i < theta.size(); ++i) {
        const double g = gradient[i];
        if (!std::isfinite(g)) {
            ++skipped;
            continue;
        }
        double delta;
        if (config_.type == OptimizerConfig::Type::Adam) {
            state_.m[i] = config_.beta1 * state_.m[i] + (1.0 - config_.beta1) * g;
            state_.v[i] = config_.beta2 * state_.v[i] + (1.0 - config_.beta2) * g * g;
            delta = (state_.m[i] / correction1) / (std::sqrt(state_.v[i] / correction2) + config_.eps);
        } else {
            delta = g;
        }
        // Clamped in double, so that a huge step cannot overflow the float to ±inf.
        const double next = double(theta[i]) - lrScale * learningRates_[i] * delta;
        theta[i] = float(std::clamp(next, double(lower_[i]), double(upper_[i])));
    }
    return skipped;
}

void Optimizer::setState(OptimizerState state) {
    if (state.m.size() != learningRates_.size() || state.v.size() != learningRates_.size())
        fail("", "optimizer",
             "saved optimiser state has " + std::to_string(state.m.size()) + " scalars, expected " +
                 std::to_string(learningRates_.size()));
    state_ = std::move(state);
}

}  // namespace psdr
