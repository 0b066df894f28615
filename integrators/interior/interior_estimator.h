// The interior term (paper Eq. 13) per sampled path, by radiative backpropagation (Eq. 16):
// record f̂(p̄) on the tape, seed it with detach(∂L/∂I[q] · weight / spp), sweep, scatter.
// PT and RIS paths differ only in their weight (1/p_c or r.W, Eq. 15).
#pragma once
#include "integrators/interior/material_contribution.h"

namespace psdr {

// Adds the path's contribution to dL/dθ into `gradients`; `adjoint` is ∂L/∂I at the path's pixel
// already divided by the sample count.
void accumulateInterior(const ContributionContext& ctx, const PathSample& path, const Color& adjoint,
                        ad::GradientBuffer& gradients);

// The path's contribution to dI/dθ_k at its pixel (RGB, before division by the sample count).
Color interiorDerivative(const ContributionContext& ctx, const PathSample& path, ad::ParamIndex k);

}  // namespace psdr
