// Surface reflectance. Direct illumination needs only the diffuse BRDF of the contract,
// f_s = albedo / π, shaded two-sided: light and viewer must be on the same side of the surface.
#pragma once
#include <string>
#include "core/texture.h"

namespace psdr {

struct DiffuseMaterial {
    std::string name;
    Texture albedo;

    Color eval(Vec2 uv) const { return albedo.eval(uv) * kInvPi; }
};

}  // namespace psdr
