// Surface reflectance. Direct illumination needs only the diffuse BRDF of the contract,
// f_s = albedo / π, shaded two-sided: light and viewer must be on the same side of the surface.
#pragma once
#include <concepts>
#include <string>
#include <psdr/ad/vector.h>
#include <psdr/core/texture.h>

namespace psdr {

struct DiffuseMaterial {
    std::string name;
    Texture albedo;

    // f_s of a given albedo: a Color, or on the tape an ad::Vec3 (a parameter or texels).
    template <class C>
    static C eval(const C& albedo) {
        return albedo * kInvPi;
    }
    // Two-sided: light and viewer on the same side, by their cosines with the geometric normal.
    static bool reflects(float cosLight, float cosView) { return cosLight * cosView > 0.0f; }
};

// The material seam (docs/architecture.md, "Emitters and materials"): f_s of an albedo on float
// (the forward path, which looks it up at the point's uv) and on the tape (the taped
// contributions, which read it through its parameter), and which sides it reflects between.
// Directions are sampled from the lights only (direct illumination), so a material has no sample
// or pdf today.
template <class M>
concept Material = requires(Color albedo, ad::Vec3<ad::Real> taped, float c) {
    { M::eval(albedo) } -> std::same_as<Color>;
    { M::eval(taped) } -> std::same_as<ad::Vec3<ad::Real>>;
    { M::reflects(c, c) } -> std::same_as<bool>;
};
static_assert(Material<DiffuseMaterial>);

}  // namespace psdr
