#include "integrators/interior/interior_estimator.h"

namespace psdr {

using ad::Real;

// Paths with nothing to differentiate: no surface hit, or p1 neither lit nor on an emitter (an
// emitter counts even when its radiance is momentarily zero: its derivative is not).
static bool contributes(const ContributionContext& ctx, const PathSample& path) {
    return path.hit && (path.lit || ctx.scene.shapes[ctx.scene.locate(path.triangle).shape].emitter >= 0);
}

void accumulateInterior(const ContributionContext& ctx, const PathSample& path, const Color& adjoint,
                        ad::GradientBuffer& gradients) {
    if (!contributes(ctx, path)) return;
    ad::begin_path<Real>();
    const ad::Vec3<Real> f = materialContribution<Real>(ctx, path);
    const Real out = f.x * adjoint.x + f.y * adjoint.y + f.z * adjoint.z;
    ad::backward(out, Real(1.0f), gradients);
}

Color interiorDerivative(const ContributionContext& ctx, const PathSample& path, ad::ParamIndex k) {
    if (!contributes(ctx, path)) return Color(0.0f);
    ad::begin_path<Real>();
    const ad::Vec3<Real> f = materialContribution<Real>(ctx, path);
    Color d;
    for (int c = 0; c < 3; ++c) {
        ad::backward(f[c], Real(1.0f));
        d[c] = ad::derivative<float>(k);
    }
    return d;
}

}  // namespace psdr
