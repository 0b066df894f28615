// Settings of the reparameterised visibility estimator (`--boundary reparam`, Loubet et al. 2019).
#pragma once

namespace psdr {

struct ReparamOptions {
    int auxiliaryRays = 4;        // rays per integral that look for the occluder (§4.3, §6 (1))
    float pixelFootprint = 2.0f;  // side, in pixels, of the square around the pixel centre they cover
    bool controlVariates = true;  // §5, Eq. 25-26 for the emitter integral: α·∂W with α from the auxiliary rays
    bool pairedBorders = true;    // pixel-border flux by antithetic pairs of points on opposite sides
    // The emitter integral has "large support" (§4.2) when the emitter's bounding sphere, seen from
    // the shading point, has an angular radius above this (radians; π/4 by default: the angular
    // speed of a plane occluder's points seen from below, ∝ cos²φ, halves from φ = 0 to 45°, so one
    // rotation no longer follows the whole silhouette, §6 (2)). Such integrals are convolved with
    // the vMF kernel (Eq. 16-18); π or more turns the convolution off.
    float convolutionAngle = 0.78539816f;
    float kappa = 1000.0f;  // the kernel's concentration (§6 (3))
    // Antithetic pairs for convolved integrals (§5.4's correlated pairs in our sampling order); the
    // kernel weight's derivative κ ω·∂(R ν) changes sign between the two halves of each pair.
    // Means: for each light sample ν, the kernel mean ω ~ k(ν, ·) and its mirror about ν, each with
    // its own auxiliary rays and rotation; they cancel where the two rotations agree.
    bool antitheticKernels = true;
    // Directions: per kernel, the light sample ν and its mirror about the mean ω (one more ray),
    // which share ω's rotation; they cancel where both are lit.
    bool mirroredDirections = true;
};

}  // namespace psdr
