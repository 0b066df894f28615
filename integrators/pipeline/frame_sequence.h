// Successive frames with temporal reuse (`--frames F`): each frame reuses the previous frame's
// reservoirs (updated on the current geometry first), optionally after burn-in frames that only
// fill the store (§7), and optionally animating one parameter by a fixed step per frame (Fig. 6).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <psdr/integrators/pipeline/gradient_renderer.h>

namespace psdr {

// "NAME.x:DELTA": move one parameter scalar by DELTA after every frame.
struct Animation {
    std::string selector;
    float delta = 0.0f;
};
Animation parseAnimation(const std::string& text);  // throws psdr::Error naming --animate

struct SequenceOptions {
    int frames = 1;
    int burnIn = 0;                      // sampling-only frames on the initial configuration
    std::optional<Animation> animation;  // its parameter must be in the DifferentiableScene
    std::function<void()> onFrame = {};  // after each frame, burn-in included (progress in logs)
};

struct SequenceResult {
    Image last, mean;
    uint64_t rays = 0;
    double seconds = 0.0;       // all frames, burn-in included
    double storeSeconds = 0.0;  // store update and k-d tree rebuild between frames
    double reuseSeconds = 0.0;  // thread time in neighbour search and merging
    uint64_t nonFinite = 0;     // samples dropped because their value was not finite
    int frames = 0;
};

// Forward frames (each frame's random numbers differ: the frame index is part of every key).
SequenceResult renderSequence(DifferentiableScene& scene, const RenderOptions& options,
                              const SequenceOptions& sequence);
// Derivative images dI/dθ_k of successive frames (interior term).
SequenceResult derivativeSequence(DifferentiableScene& scene, ad::ParamIndex k, const GradientOptions& options,
                                  const SequenceOptions& sequence);

}  // namespace psdr
