// Scenes shared by several tests, as scene JSON.
#pragma once
#include <nlohmann/json.hpp>

namespace psdr::test {

// A 4×4 floor (albedo (0.5, 0.4, 0.3) unless given) under a 1×1 Lambertian emitter of radiance
// (5, 4, 3) at z = 1 facing down, centred at (0.1, 0, 1); an 8×8 camera between them looks down, so
// it sees the lit floor and never the emitter.
nlohmann::json floorUnderLight(nlohmann::json albedo = {0.5, 0.4, 0.3});

// floorUnderLight with a 0.2 box ("box", translated by (0.3, 0.2, 0.3)) between the floor and the
// light: the camera sees its silhouette and the shadow it casts, so dL/d(box.translate.x) has
// interior, primary, pixel and secondary parts.
nlohmann::json boxOverLitFloor();

// A floor with an occluding box and eight lights of very different power (some spot-like),
// seen from above at an angle by an 8×8 camera.
nlohmann::json occludedManyLights();

// data/scenes/shadow/shadow.json with a size × size camera: a floor under a square light, a black
// square occluder ("occluder") between them, and a camera under the occluder that sees only the
// floor and the shadow, so every derivative w.r.t. the occluder is a secondary-boundary term.
nlohmann::json shadowScene(int size);

}  // namespace psdr::test
