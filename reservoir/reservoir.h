// Reservoirs and streaming RIS (paper Algorithm 1, after Bitterli et al. 2020): one sample y kept
// from a stream of weighted candidates with probability w / w_sum.
#pragma once
#include <cstdint>

namespace psdr {

template <class Sample>
struct Reservoir {
    Sample y{};
    float wSum = 0.0f;
    float M = 0.0f;        // number of candidates (confidence); float so merges can weight it
    float W = 0.0f;        // unbiased contribution weight of y: w_sum / (p̂(y) · M)
    float targetY = 0.0f;  // p̂(y) at this reservoir's shading point, kept to finish W

    // UpdateReservoir (Alg. 1, lines 1-8); u is the uniform random number for the selection.
    bool update(const Sample& x, float w, float targetX, float u) {
        wSum += w;
        M += 1.0f;
        if (w > 0.0f && u * wSum < w) {
            y = x;
            targetY = targetX;
            return true;
        }
        return false;
    }

    // Alg. 1, line 17: W = w_sum / (p̂(y) · M), 0 when nothing with p̂ > 0 was seen.
    void finalize() { W = (targetY > 0.0f && M > 0.0f) ? wSum / (targetY * M) : 0.0f; }
};

}  // namespace psdr
