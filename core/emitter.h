// One-sided area emitters of the contract: radiance L·max(0, cos θ)^exponent towards the side of the
// geometric normal, nothing from the back. exponent 0 is Lambertian, larger values are spot-like.
#pragma once
#include <cmath>
#include "core/math.h"

namespace psdr {

struct AreaEmitter {
    Color radiance{0.0f};
    float exponent = 0.0f;
    int mesh = -1;

    // Emitted radiance towards a direction making cos θ with the geometric normal.
    Color emitted(float cosTheta) const {
        if (!(cosTheta > 0.0f)) return Color(0.0f);
        return exponent == 0.0f ? radiance : radiance * std::pow(cosTheta, exponent);
    }
    // Power per unit area per unit radiance: ∫ cos^n θ · cos θ dω = 2π / (n + 2).
    float powerFactor() const { return 2.0f * kPi / (exponent + 2.0f); }
};

}  // namespace psdr
