// The interior term (paper Eq. 13) per sampled path, by radiative backpropagation (Eq. 16): the
// path's material-form contribution f̂(p̄) recorded on the tape; the pass's sink seeds it with
// detach(∂L/∂I[q] / spp) and sweeps it (integrators/pipeline/tape_sink.h). PT, RIS and ReSTIR
// paths differ only in their weight (1/p_c or r.W, Eq. 15), which the path carries.
#pragma once

#include <psdr/integrators/interior/material_contribution.h>

namespace psdr {

class InteriorEstimator {
public:
    explicit InteriorEstimator(const ContributionContext& ctx) : ctx_(ctx) {}

    // Paths with nothing to differentiate: no surface hit, or p1 neither lit nor on an emitter (an
    // emitter counts even when its radiance is momentarily zero: its derivative is not).
    bool contributes(const PathSample& path) const {
        return path.hit && (path.lit || ctx_.scene.shapes[ctx_.scene.locate(path.triangle).shape].emitter >= 0);
    }

    ad::Vec3<ad::Real> record(const PathSample& path) const { return materialContribution<ad::Real>(ctx_, path); }
    ad::Vec3<ad::Real> record(const CameraSample& sample) const { return record(sample.path); }

private:
    ContributionContext ctx_;
};

}  // namespace psdr
