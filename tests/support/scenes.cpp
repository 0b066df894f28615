#include "scenes.h"

#include <cmath>
#include <fstream>
#include <string>

#include "test_scene.h"

namespace psdr::test {

using nlohmann::json;

json floorUnderLight(json albedo) {
    return {{"camera",
             {{"eye", {0.3, 0.2, 0.8}}, {"target", {0.3, 0.2, 0.0}}, {"fov_y_deg", 70}, {"width", 8}, {"height", 8}}},
            {"materials", {{"floor", {{"type", "diffuse"}, {"albedo", albedo}}}}},
            {"shapes",
             {{{"name", "floor"}, {"type", "rectangle"}, {"size", {4, 4}}, {"material", "floor"}},
              {{"name", "light"},
               {"type", "rectangle"},
               {"size", {1, 1}},
               {"emitter", {{"radiance", {5, 4, 3}}}},
               {"transform", {{"translate", {0.1, 0, 1}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
}

json boxOverLitFloor() {
    json scene = floorUnderLight();
    scene["shapes"].push_back({{"name", "box"},
                               {"type", "cube"},
                               {"size", 0.2},
                               {"material", "floor"},
                               {"transform", {{"translate", {0.3, 0.2, 0.3}}}}});
    return scene;
}

json occludedManyLights() {
    json shapes = {{{"name", "floor"}, {"type", "rectangle"}, {"size", {6, 6}}, {"material", "white"}},
                   {{"name", "box"},
                    {"type", "cube"},
                    {"size", 0.6},
                    {"material", "white"},
                    {"transform", {{"translate", {0.1, 0.0, 0.35}}}}}};
    for (int i = 0; i < 8; ++i) {
        const double phi = 2.0 * M_PI * i / 8.0;
        shapes.push_back(
            {{"name", "light" + std::to_string(i)},
             {"type", "rectangle"},
             {"size", {0.25, 0.25}},
             {"emitter", {{"radiance", {2.0 + 30.0 * (i % 3), 5.0, 1.0 + i}}, {"exponent", i % 2 ? 4 : 0}}},
             {"transform",
              {{"translate", {1.2 * std::cos(phi), 1.2 * std::sin(phi), 1.0 + 0.2 * i}},
               {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}});
    }
    return {{"camera",
             {{"eye", {0.0, -2.5, 2.5}},
              {"target", {0, 0, 0}},
              {"up", {0, 1, 0}},
              {"fov_y_deg", 50},
              {"width", 8},
              {"height", 8}}},
            {"materials", {{"white", {{"type", "diffuse"}, {"albedo", {0.7, 0.6, 0.5}}}}}},
            {"shapes", shapes}};
}

json shadowScene(int size) {
    json scene = json::parse(std::ifstream(projectData("scenes/shadow/shadow.json")));
    scene["camera"]["width"] = size;
    scene["camera"]["height"] = size;
    return scene;
}

}  // namespace psdr::test
