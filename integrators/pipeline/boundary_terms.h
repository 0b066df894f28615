// The boundary terms of the gradient pipeline (Algorithm 7, lines 4-5): the primary and pixel
// boundaries (reusing the interior reservoirs, Algorithm 5) and the secondary boundary (with its
// own edge reservoirs, Algorithm 6). Each samples its discontinuity points without
// differentiation, then records the normal velocity of each point on the tape and sweeps it with
// its detached weight. Results do not depend on the thread count.
#pragma once
#include <span>
#include "integrators/pipeline/differentiable_scene.h"
#include "integrators/pipeline/gradient_renderer.h"
#include "reservoir/edge_reservoir_store.h"

namespace psdr {

// Adds the selected boundary terms of dL/dθ for ∂L/∂I = adjoint into `gradient`. The primary and
// pixel boundaries reuse reservoirs.previous; the secondary boundary reuses previousEdges and
// writes nextEdges (reservoirs.next is not used).
PassStatistics accumulateBoundaryGradient(const DifferentiableScene& scene, const Image& adjoint,
                                          const GradientOptions& options, ReservoirPass reservoirs,
                                          std::span<double> gradient);

// Adds the selected boundary terms of dI/dθ_k into per-pixel sums (`sums` holds the pixel count
// entries; boundary samples are already normalised, so the caller must not divide them by spp).
PassStatistics accumulateBoundaryDerivative(const DifferentiableScene& scene, ad::ParamIndex k,
                                            const GradientOptions& options, ReservoirPass reservoirs,
                                            std::vector<glm::dvec3>& sums);

}  // namespace psdr
