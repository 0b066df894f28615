#include "bench/scaling/scaling_scene.h"

#include <algorithm>
#include <cmath>

namespace psdr::scaling {

TriangleMesh makeBumpyGrid(int n, float size) {
    TriangleMesh mesh;
    const float amplitude = 0.05f * size, frequency = 2.0f * kPi * 4.0f;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float u = float(i) / float(n), v = float(j) / float(n);
            const float z = amplitude * std::sin(frequency * u) * std::sin(frequency * v);
            mesh.objectPositions.push_back(Vec3((u - 0.5f) * size, (v - 0.5f) * size, z));
        }
    const auto vertex = [n](int i, int j) { return unsigned(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // Counter-clockwise seen from +z, like makeRectangle.
            mesh.triangles.push_back({vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1)});
            mesh.triangles.push_back({vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1)});
        }
    return mesh;
}

int gridSideFor(int triangles) { return std::max(1, int(std::lround(std::sqrt(double(triangles) / 2.0)))); }

TriangleMesh makeEmitterGrid(int count, float area, float z) {
    constexpr float span = 1.6f;  // side of the square the cells cover
    const int cells = int(std::ceil(std::sqrt(double(count))));
    const float pitch = span / float(cells), leg = std::sqrt(2.0f * area / float(count));
    TriangleMesh mesh;
    for (int t = 0; t < count; ++t) {
        const float x = -span / 2 + pitch * (float(t % cells) + 0.5f) - leg / 3;
        const float y = -span / 2 + pitch * (float(t / cells) + 0.5f) - leg / 3;
        const unsigned base = unsigned(mesh.objectPositions.size());
        // (0, L) × (L, 0) points down: the emitters face the floor.
        mesh.objectPositions.insert(mesh.objectPositions.end(), {{x, y, z}, {x, y + leg, z}, {x + leg, y, z}});
        mesh.triangles.push_back({base, base + 1, base + 2});
    }
    return mesh;
}

Scene makeScalingScene(const SceneSize& size) {
    Scene scene;
    scene.source = "scaling scene";
    scene.cameras.emplace_back(Vec3(0.0f, -2.2f, 2.0f), Vec3(0.0f, 0.0f, 0.2f), Vec3(0.0f, 0.0f, 1.0f), 45.0f,
                               size.resolution, size.resolution);
    scene.materials.push_back({"floor", Texture(Color(0.6f, 0.55f, 0.5f))});
    scene.materials.push_back({"occluder", Texture(Color(0.4f, 0.5f, 0.6f))});

    Shape floor{"floor", makeRectangle(4.0f, 4.0f), 0, -1};
    Shape occluder{"occluder", makeBumpyGrid(gridSideFor(size.meshTriangles), 1.0f), 1, -1};
    occluder.mesh.transform.translate = Vec3(0.0f, 0.0f, 0.6f);
    // Constant total area and radiance: the emitted power does not change with the count.
    Shape lights{"lights", makeEmitterGrid(size.emitterTriangles, 0.25f, 1.5f), -1, 0};
    scene.emitters.push_back(AreaEmitter{Color(20.0f), 0.0f, 2});
    scene.shapes = {std::move(floor), std::move(occluder), std::move(lights)};
    scene.finalize();
    return scene;
}

}  // namespace psdr::scaling
