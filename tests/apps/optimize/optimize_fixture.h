// A small texture-recovery problem shared by the optimize tests: an 8×8 canvas texture seen by a
// 32×32 camera, lit by a large dim emitter and a small bright spot-like one; the start texture is
// grey (0.5), the true one uniform noise in [0.1, 0.9] (RMSE 0.23 from the start), both written as
// linear EXR so that the reference is exact.
#pragma once
#include <string>
#include <nlohmann/json.hpp>
#include <psdr/core/rng.h>
#include "tests/support/test_scene.h"

namespace psdr::test {

inline nlohmann::json canvasScene(const std::string& texture) {
    return {
        {"camera",
         {{"eye", {0, 0, 2}},
          {"target", {0, 0, 0}},
          {"up", {0, 1, 0}},
          {"fov_y_deg", 28},
          {"width", 32},
          {"height", 32}}},
        {"materials", {{"canvas", {{"type", "diffuse"}, {"albedo", {{"texture", texture}}}}}}},
        {"shapes",
         {{{"name", "canvas"}, {"type", "rectangle"}, {"size", {1, 1}}, {"material", "canvas"}},
          {{"name", "fill"},
           {"type", "rectangle"},
           {"size", {2, 2}},
           {"emitter", {{"radiance", {0.5, 0.5, 0.5}}}},
           {"transform", {{"translate", {0, 0, 2.5}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}},
          {{"name", "spot"},
           {"type", "rectangle"},
           {"size", {0.1, 0.1}},
           {"emitter", {{"radiance", {150, 150, 150}}, {"exponent", 4}}},
           {"transform", {{"translate", {0.6, 0.4, 1.2}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
}

// Writes start.exr, true.exr, scene.json and target.json into dir; returns a config (method and
// iterations to be set by the caller) whose paths are relative to dir.
inline nlohmann::json writeCanvasProblem(const TempDir& dir) {
    Image start(8, 8, Color(0.5f)), truth(8, 8);
    Rng rng(7, 0, 0, 0, 0);
    for (Color& c : truth.pixels())
        c = Color(0.1f + 0.8f * rng.next(), 0.1f + 0.8f * rng.next(), 0.1f + 0.8f * rng.next());
    writeImage(start, dir.path() / "start.exr");
    writeImage(truth, dir.path() / "true.exr");
    dir.write("scene.json", canvasScene("start.exr").dump(2));
    dir.write("target.json", canvasScene("true.exr").dump(2));
    return {{"scene", "scene.json"},
            {"target_scene", "target.json"},
            {"target_spp", 64},
            {"parameters", {{{"name", "canvas.albedo"}, {"lr", 0.05}}}},
            {"reference", {{"canvas.albedo", "true.exr"}}},
            {"loss", "l2"},
            {"iterations", 10},
            {"method", "restir"},
            {"spp", 2},
            {"candidates", 4},
            {"burn_in", 4},
            {"seed", 1},
            {"snapshot_every", 1000}};
}

}  // namespace psdr::test
