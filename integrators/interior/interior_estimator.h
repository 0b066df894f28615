// The interior term (paper Eq. 13) per sampled path, by radiative backpropagation (Eq. 16):
// record f̂(p̄) on the tape, seed it with detach(∂L/∂I[q] · weight / spp), sweep, scatter.
// PT, RIS and ReSTIR paths differ only in their weight (1/p_c or r.W, Eq. 15).
#pragma once

#include "integrators/interior/material_contribution.h"

namespace psdr {

// Paths with nothing to differentiate: no surface hit, or p1 neither lit nor on an emitter (an
// emitter counts even when its radiance is momentarily zero: its derivative is not).
inline bool interiorContributes(const ContributionContext& ctx, const PathSample& path) {
    return path.hit && (path.lit || ctx.scene.shapes[ctx.scene.locate(path.triangle).shape].emitter >= 0);
}

// Calls sink(param, dL/dθ_param) for each parameter adjoint of the path's contribution (a
// parameter read twice is visited twice); `adjoint` is ∂L/∂I at the path's pixel already divided
// by the sample count. Returns false and calls nothing when some adjoint is not finite (e.g. 1/r³
// overflowing as r → 0), so that a single path cannot poison dL/dθ; the caller counts it.
template <class Sink>
bool accumulateInterior(const ContributionContext& ctx, const PathSample& path, const Color& adjoint, Sink&& sink) {
    if (!interiorContributes(ctx, path)) return true;
    ad::begin_path<ad::Real>();
    const ad::Vec3<ad::Real> f = materialContribution<ad::Real>(ctx, path);
    const ad::Real out = ad::dot(f, ad::Vec3<ad::Real>(adjoint));  // one fused node, edges to f only
    ad::backward(out, ad::Real(1.0f));
    const ad::Tape<float>& tape = ad::Tape<float>::local();
    if (!tape.adjoints_finite()) return false;
    tape.for_each_adjoint(sink);
    return true;
}

// The path's contribution to dI/dθ_k at its pixel (RGB, before division by the sample count).
Color interiorDerivative(const ContributionContext& ctx, const PathSample& path, ad::ParamIndex k);

}  // namespace psdr
