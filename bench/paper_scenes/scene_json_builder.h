// Building scene JSON (docs/scene-format.md) and bench.json (docs/bench-scenes.md) documents
// for the generated scenes: shapes placed by position and facing direction, spot lights aimed
// at a point, walls with openings.
#pragma once
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "reproducible_output.h"

namespace psdr::paper_scenes {

using glm::dvec2;
using glm::dvec3;

Json vec3(const dvec3& v);

// Transforms, composed by the loader as T·R·S.
Json translated(const dvec3& translate);
Json rotated(const dvec3& translate, const dvec3& axis, double angleDegrees, double scale = 1.0);
// Turns the object's +z axis (a rectangle's normal, an emitter's direction) onto `normal` by the
// shortest rotation (about +y when `normal` is −z, so the object's +y stays up).
Json facing(const dvec3& translate, const dvec3& normal);

Json camera(const dvec3& eye, const dvec3& target, double fovYDegrees, const dvec3& up = {0, 1, 0});
Json diffuse(const dvec3& albedo);
Json diffuseTexture(const std::string& file);

Json rectangle(const std::string& name, dvec2 size, const std::string& material, const Json& transform);
Json meshShape(const std::string& name, const std::string& file, const std::string& material, const Json& transform);
Json withEmitter(Json shape, const dvec3& radiance, double exponent = 0.0);
// A square emitter of side `side` at `position` facing `aim` (spot-like when exponent > 0).
Json aimedEmitter(const std::string& name, double side, const dvec3& position, const dvec3& aim, const dvec3& radiance,
                  double exponent);

// A wall rectangle of `size` centred at `centre`, facing `normal`, with a rectangular hole
// (`holeCentre`, `holeSize` in the wall's own x/y coordinates): up to four rectangles named
// name_left, name_right, name_below, name_above (pieces of zero size are left out).
std::vector<Json> wallWithOpening(const std::string& name, dvec2 size, const dvec3& centre, const dvec3& normal,
                                  dvec2 holeCentre, dvec2 holeSize, const std::string& material);

// One derivative a benchmark takes: a `grad --param` selector, the terms it exercises, and for
// the paper's dynamic sequences the per-frame motion (`--animate`).
struct BenchDerivative {
    std::string param;
    std::vector<std::string> terms;
    std::string animate;  // empty: a static scene
};

Json benchDocument(const std::string& paper, const std::vector<BenchDerivative>& derivatives,
                   const std::vector<std::string>& optimize);

}  // namespace psdr::paper_scenes
