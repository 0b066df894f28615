// Spatiotemporal reuse (paper Algorithm 3, read as the note reservoir-reuse.md spells it out):
// the current reservoir r0 and neighbours r1..rk are resampled with weights p̂(r_i.y; p0)·r_i.W·r_i.M,
// and the result's W is normalised by Z = Σ_i [p̂(s.y; p_i) > 0]·r_i.M so that the estimator stays
// unbiased when the neighbours' domains differ. Confidence M of reused reservoirs is capped.
#pragma once
#include <algorithm>
#include <span>
#include "reservoir/reservoir.h"

namespace psdr {

template <class Sample>
struct ReuseCandidate {
    Sample y;
    float W, M;
    float targetAtCurrent = -1.0f;  // p̂(y; p0) when already known (the current reservoir), else < 0
};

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
        const float M = i == 0 ? r.M : std::min(r.M, confidenceCap);
        totalM += M;
        const float targetAtCurrent = !(r.W > 0.0f) ? 0.0f : r.targetAtCurrent >= 0.0f ? r.targetAtCurrent : target(r.y, size_t(0));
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
        const float M = i == 0 ? inputs[i].M : std::min(inputs[i].M, confidenceCap);
        if (i == 0 || i == producer || target(s.y, i) > 0.0f) Z += M;
    }
    // Z = 0 (no input with confidence could have produced s.y) leaves W at 0 rather than w/0.
    if (Z > 0.0f) s.W = s.wSum / (Z * s.targetY);
    return s;
}

}  // namespace psdr
