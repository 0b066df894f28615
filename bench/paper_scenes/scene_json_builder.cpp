#include "scene_json_builder.h"

#include <cmath>
#include <numbers>

namespace psdr::paper_scenes {
namespace {

constexpr int kResolution = 128;

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// The axis and angle (degrees) of the turn that takes +z onto the unit vector n. Turning to −z
// goes about +y so that the object's +y stays up.
void turnFromZ(const dvec3& n, dvec3& axis, double& angleDegrees) {
    const dvec3 cross(-n.y, n.x, 0.0);  // z × n
    const double sine = glm::length(cross);
    if (sine < 1e-12) {
        axis = dvec3(0, 1, 0);
        angleDegrees = n.z > 0.0 ? 0.0 : 180.0;
        return;
    }
    axis = cross / sine;
    angleDegrees = degrees(std::atan2(sine, n.z));
}

dvec3 rotate(const dvec3& v, const dvec3& axis, double angleDegrees) {
    const double a = angleDegrees * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
    return c * v + s * glm::cross(axis, v) + (1.0 - c) * glm::dot(axis, v) * axis;  // Rodrigues
}

// Where `facing(·, normal)` sends a local direction.
dvec3 faceDirection(const dvec3& normal, const dvec3& local) {
    dvec3 axis;
    double angle;
    turnFromZ(glm::normalize(normal), axis, angle);
    return rotate(local, axis, angle);
}

}  // namespace

Json vec3(const dvec3& v) { return Json::array({v.x, v.y, v.z}); }

Json translated(const dvec3& translate) { return Json{{"translate", vec3(translate)}}; }

Json rotated(const dvec3& translate, const dvec3& axis, double angleDegrees, double scale) {
    Json t{{"translate", vec3(translate)}, {"rotate", {{"axis", vec3(axis)}, {"angle_deg", angleDegrees}}}};
    if (scale != 1.0) t["scale"] = scale;
    return t;
}

Json facing(const dvec3& translate, const dvec3& normal) {
    dvec3 axis;
    double angle;
    turnFromZ(glm::normalize(normal), axis, angle);
    return angle == 0.0 ? translated(translate) : rotated(translate, axis, angle);
}

Json camera(const dvec3& eye, const dvec3& target, double fovYDegrees, const dvec3& up) {
    return Json{{"eye", vec3(eye)},         {"target", vec3(target)}, {"up", vec3(up)},
                {"fov_y_deg", fovYDegrees}, {"width", kResolution},   {"height", kResolution}};
}

Json diffuse(const dvec3& albedo) { return Json{{"type", "diffuse"}, {"albedo", vec3(albedo)}}; }

Json diffuseTexture(const std::string& file) { return Json{{"type", "diffuse"}, {"albedo", {{"texture", file}}}}; }

Json rectangle(const std::string& name, dvec2 size, const std::string& material, const Json& transform) {
    Json shape{{"name", name}, {"type", "rectangle"}, {"size", Json::array({size.x, size.y})}};
    if (!material.empty()) shape["material"] = material;
    shape["transform"] = transform;
    return shape;
}

Json meshShape(const std::string& name, const std::string& file, const std::string& material, const Json& transform) {
    return Json{{"name", name}, {"type", "mesh"}, {"file", file}, {"material", material}, {"transform", transform}};
}

Json withEmitter(Json shape, const dvec3& radiance, double exponent) {
    shape["emitter"] = Json{{"radiance", vec3(radiance)}};
    if (exponent != 0.0) shape["emitter"]["exponent"] = exponent;
    return shape;
}

Json aimedEmitter(const std::string& name, double side, const dvec3& position, const dvec3& aim, const dvec3& radiance,
                  double exponent) {
    return withEmitter(rectangle(name, {side, side}, "", facing(position, aim - position)), radiance, exponent);
}

std::vector<Json> wallWithOpening(const std::string& name, dvec2 size, const dvec3& centre, const dvec3& normal,
                                  dvec2 holeCentre, dvec2 holeSize, const std::string& material) {
    const dvec3 across = faceDirection(normal, {1, 0, 0}), up = faceDirection(normal, {0, 1, 0});
    const dvec2 lo = -0.5 * size, hi = 0.5 * size;
    const dvec2 holeLo = holeCentre - 0.5 * holeSize, holeHi = holeCentre + 0.5 * holeSize;
    struct Piece {
        const char* suffix;
        dvec2 lo, hi;
    };
    const Piece pieces[] = {{"_left", lo, {holeLo.x, hi.y}},
                            {"_right", {holeHi.x, lo.y}, hi},
                            {"_below", {holeLo.x, lo.y}, {holeHi.x, holeLo.y}},
                            {"_above", {holeLo.x, holeHi.y}, {holeHi.x, hi.y}}};
    std::vector<Json> shapes;
    for (const Piece& p : pieces) {
        const dvec2 extent = p.hi - p.lo, middle = 0.5 * (p.lo + p.hi);
        if (extent.x <= 1e-9 || extent.y <= 1e-9) continue;
        shapes.push_back(
            rectangle(name + p.suffix, extent, material, facing(centre + middle.x * across + middle.y * up, normal)));
    }
    return shapes;
}

Json benchDocument(const std::string& paper, const std::vector<BenchDerivative>& derivatives,
                   const std::vector<std::string>& optimize) {
    Json list = Json::array();
    for (const BenchDerivative& d : derivatives) {
        Json entry{{"param", d.param}, {"terms", d.terms}};
        if (!d.animate.empty()) entry["animate"] = d.animate;
        list.push_back(entry);
    }
    return Json{
        {"version", 1}, {"scene", "scene.json"}, {"paper", paper}, {"derivatives", list}, {"optimize", optimize}};
}

}  // namespace psdr::paper_scenes
