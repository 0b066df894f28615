// Spatiotemporal reuse (paper Algorithm 3, read as docs/derivations.md §6 spells it out):
// the current reservoir r0 and neighbours r1..rk are resampled with weights p̂(r_i.y; p0)·r_i.W·r_i.M,
// and the result's W is normalised by Z = Σ_i [p̂(s.y; p_i) > 0]·r_i.M so that the estimator stays
// unbiased when the neighbours' domains differ. Confidence M of reused reservoirs is capped.
// pairwiseReuse is the alternative weighting (ReuseWeights::Pairwise): generalised pairwise MIS
// (after Bitterli 2022 and Lin et al. 2022), which stays bounded where the domains differ.
#pragma once
#include <algorithm>
#include <span>
#include <psdr/reservoir/reservoir.h>

namespace psdr {

// How the inputs of a reuse are weighted.
enum class ReuseWeights {
    Auto,        // Pairwise when the geometry moves between the passes, Algorithm3 otherwise
    Algorithm3,  // the paper's: w_i = p̂(y_i; p0)·W_i·M_i, W = w_sum / (Z·p̂(y; p0))
    Pairwise,    // pairwise MIS between the current reservoir and each neighbour
};

// What Auto stands for. Under motion Algorithm 3 is unbiased only with every neighbour's exact
// domain, and even then its W ∝ 1/p̂_i makes fireflies that feed on themselves; pairwise MIS stays
// bounded (measurements in docs/restir.md).
inline ReuseWeights resolveReuseWeights(ReuseWeights requested, bool geometryMoves) {
    if (requested != ReuseWeights::Auto) return requested;
    return geometryMoves ? ReuseWeights::Pairwise : ReuseWeights::Algorithm3;
}

template <class Sample>
struct ReuseCandidate {
    Sample y;
    float W, M;
    float targetAtCurrent = -1.0f;  // p̂(y; p0) when already known (the current reservoir), else < 0

    // This input as a reservoir on its own: what a reuse without neighbours returns.
    Reservoir<Sample> alone() const {
        Reservoir<Sample> r;
        r.y = y, r.W = W, r.M = M, r.targetY = targetAtCurrent;
        return r;
    }
};

// The confidence input i brings to a reuse: its M, capped for the reused inputs (i > 0).
inline float reuseConfidence(float M, size_t i, float confidenceCap) { return i == 0 ? M : std::min(M, confidenceCap); }

// target(y, i): p̂ of sample y at the shading point of input i (i = 0: the current one), visibility
// included. uniforms(i) gives the selection uniform for input i. Returns s with s.W per line 13.
template <class Sample, class Target, class Uniform>
Reservoir<Sample> spatiotemporalReuse(std::span<const ReuseCandidate<Sample>> inputs, float confidenceCap,
                                      const Target& target, const Uniform& uniform) {
    Reservoir<Sample> s;
    float totalM = 0.0f;
    size_t producer = 0;  // the input s.y came from
    for (size_t i = 0; i < inputs.size(); ++i) {
        const ReuseCandidate<Sample>& r = inputs[i];
        const float M = reuseConfidence(r.M, i, confidenceCap);
        totalM += M;
        const float targetAtCurrent = !(r.W > 0.0f)               ? 0.0f
                                      : r.targetAtCurrent >= 0.0f ? r.targetAtCurrent
                                                                  : target(r.y, size_t(0));
        const float w = targetAtCurrent * r.W * M;
        s.wSum += w;
        if (w > 0.0f && uniform(i) * s.wSum < w) {
            s.y = r.y;
            s.targetY = targetAtCurrent;
            producer = i;
        }
    }
    s.M = totalM;
    if (!(s.targetY > 0.0f)) return s;  // nothing usable: W stays 0
    // Z: the confidence of every input that could have produced s.y (p̂(s.y; p_i) > 0). The
    // input that did produce it always counts: its domain held s.y when it was made, even if the
    // geometry has moved since and p̂ on the current geometry says otherwise (testing it there
    // drops its M from Z but not its weight from w_sum, and makes fireflies of W).
    float Z = 0.0f;
    for (size_t i = 0; i < inputs.size(); ++i) {
        const float M = reuseConfidence(inputs[i].M, i, confidenceCap);
        if (i == 0 || i == producer || target(s.y, i) > 0.0f) Z += M;
    }
    // Z = 0 (no input with confidence could have produced s.y) leaves W at 0 rather than w/0.
    if (Z > 0.0f) s.W = s.wSum / (Z * s.targetY);
    return s;
}

// Pairwise MIS reuse. With confidences c_0 (the current reservoir) and c_i (neighbours, capped),
// C_n = Σ_{i≥1} c_i, pair weights ω_i = c_i / C_n and the current input's confidence within pair i
// a_i = c_0·c_i / C_n, the MIS weights
//   m_i(x) = ω_i·c_i·p̂_i(x) / D_i(x),   m_0(x) = Σ_i ω_i·a_i·p̂_0(x) / D_i(x),
//   D_i(x) = c_i·p̂_i(x) + a_i·p̂_0(x),
// sum to 1 wherever p̂_0(x) > 0, and equal the confidence-weighted balance heuristic c_i / Σ c when
// all domains agree. Resampling weights are m_i(y_i)·p̂_0(y_i)·W_i and W = w_sum / p̂_0(s.y). A
// neighbour whose domain gives its own sample a low p̂_i(y_i) gets a weight that falls with it,
// where Algorithm 3 multiplies its W (∝ 1/p̂_i) by p̂_0 and makes a firefly. target(y, i) is p̂ of
// y at input i's shading point on input i's geometry; 2 evaluations per neighbour plus p̂_0(y_i).
template <class Sample, class Target, class Uniform>
Reservoir<Sample> pairwiseReuse(std::span<const ReuseCandidate<Sample>> inputs, float confidenceCap,
                                const Target& target, const Uniform& uniform) {
    constexpr size_t kMaxInputs = 33;
    const size_t n = std::min(inputs.size(), kMaxInputs);
    float c[kMaxInputs], ownTarget[kMaxInputs], currentAtNeighbour[kMaxInputs];
    float neighbourConfidence = 0.0f;
    for (size_t i = 0; i < n; ++i) {
        c[i] = reuseConfidence(inputs[i].M, i, confidenceCap);
        if (i > 0) neighbourConfidence += c[i];
    }
    if (!(neighbourConfidence > 0.0f)) return inputs[0].alone();
    const ReuseCandidate<Sample>& r0 = inputs[0];
    const float current = r0.W > 0.0f ? r0.targetAtCurrent : 0.0f;  // p̂_0(y_0)
    for (size_t i = 1; i < n; ++i) {
        ownTarget[i] = inputs[i].W > 0.0f ? target(inputs[i].y, i) : 0.0f;  // p̂_i(y_i)
        currentAtNeighbour[i] = current > 0.0f ? target(r0.y, i) : 0.0f;    // p̂_i(y_0)
    }
    auto ratio = [](float numerator, float denominator) { return denominator > 0.0f ? numerator / denominator : 0.0f; };

    Reservoir<Sample> s;
    s.M = c[0] + neighbourConfidence;
    for (size_t i = 0; i < n; ++i) {
        float m = 0.0f, targetAtCurrent = 0.0f;
        if (i == 0) {
            targetAtCurrent = current;
            for (size_t j = 1; j < n; ++j) {
                const float a = c[0] * c[j] / neighbourConfidence;
                m += c[j] / neighbourConfidence * ratio(a * current, c[j] * currentAtNeighbour[j] + a * current);
            }
        } else if (ownTarget[i] > 0.0f) {
            targetAtCurrent =
                inputs[i].targetAtCurrent >= 0.0f ? inputs[i].targetAtCurrent : target(inputs[i].y, size_t(0));
            const float a = c[0] * c[i] / neighbourConfidence;
            m = c[i] / neighbourConfidence * ratio(c[i] * ownTarget[i], c[i] * ownTarget[i] + a * targetAtCurrent);
        }
        const float w = m * targetAtCurrent * inputs[i].W;
        s.wSum += w;
        if (w > 0.0f && uniform(i) * s.wSum < w) {
            s.y = inputs[i].y;
            s.targetY = targetAtCurrent;
        }
    }
    if (s.targetY > 0.0f) s.W = s.wSum / s.targetY;
    return s;
}

// The reuse of `weights` (Auto unresolved: Algorithm 3).
template <class Sample, class Target, class Uniform>
Reservoir<Sample> reuseReservoirs(ReuseWeights weights, std::span<const ReuseCandidate<Sample>> inputs,
                                  float confidenceCap, const Target& target, const Uniform& uniform) {
    return weights == ReuseWeights::Pairwise ? pairwiseReuse<Sample>(inputs, confidenceCap, target, uniform)
                                             : spatiotemporalReuse<Sample>(inputs, confidenceCap, target, uniform);
}

}  // namespace psdr
