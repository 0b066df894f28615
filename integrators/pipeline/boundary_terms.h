// The boundary terms of the gradient pipeline (Algorithm 7, lines 4-5, here the primary and pixel
// boundaries): each samples its discontinuity points without differentiation, then records the
// normal velocity of each point on the tape and sweeps it with its detached weight.
#pragma once
#include <span>
#include "integrators/pipeline/differentiable_scene.h"
#include "integrators/pipeline/gradient_renderer.h"

namespace psdr {

// Adds the selected boundary terms of dL/dθ for ∂L/∂I = adjoint into `gradient`.
PassStatistics accumulateBoundaryGradient(const DifferentiableScene& scene, const Image& adjoint,
                                          const GradientOptions& options, const ReservoirStore* previous,
                                          std::span<double> gradient);

// Adds the selected boundary terms of dI/dθ_k into per-pixel sums (`sums` holds the pixel count
// entries; boundary samples are already normalised, so the caller must not divide them by spp).
PassStatistics accumulateBoundaryDerivative(const DifferentiableScene& scene, ad::ParamIndex k,
                                            const GradientOptions& options, const ReservoirStore* previous,
                                            std::vector<glm::dvec3>& sums);

}  // namespace psdr
