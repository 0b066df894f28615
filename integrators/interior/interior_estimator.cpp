#include "integrators/interior/interior_estimator.h"

namespace psdr {

Color interiorDerivative(const ContributionContext& ctx, const PathSample& path, ad::ParamIndex k) {
    if (!interiorContributes(ctx, path)) return Color(0.0f);
    ad::begin_path<ad::Real>();
    const ad::Vec3<ad::Real> f = materialContribution<ad::Real>(ctx, path);
    Color d;
    for (int c = 0; c < 3; ++c) {
        ad::backward(f[c], ad::Real(1.0f));
        d[c] = ad::derivative<float>(k);
    }
    return d;
}

}  // namespace psdr
