// Settings of the reparameterised visibility estimator (`--boundary reparam`, Loubet et al. 2019).
#pragma once

namespace psdr {

struct ReparamOptions {
    int auxiliaryRays = 4;       // rays per integral that look for the occluder (§4.3, §6 (1))
    float pixelFootprint = 2.0f; // side, in pixels, of the square around the pixel centre they cover
    bool controlVariates = true; // §5, Eq. 25-26 for the emitter integral: α·∂W with α from the auxiliary rays
    bool pairedBorders = true;   // pixel-border flux by antithetic pairs of points on opposite sides
};

}  // namespace psdr
