// Procedural scenes for the scaling benchmark: a floor, a bumpy square occluder of a chosen
// triangle count, and a grid of small emitter triangles of constant total power above it, seen
// from an angle by a square camera. Only the quantity being scaled changes between scenes of a
// ladder, so time differences are due to it.
#pragma once
#include <psdr/core/scene.h>

namespace psdr::scaling {

struct SceneSize {
    int resolution = 128;       // camera width = height
    int emitterTriangles = 16;  // one emitter shape "lights" of this many disjoint triangles
    int meshTriangles = 2048;   // the occluder "occluder"; rounded to 2·n² (an n×n quad grid)
};

// An n×n grid of quads over [-size/2, size/2]², 2n² triangles, raised by a smooth bump pattern so
// that its edges are not coplanar (boundary terms see silhouettes everywhere).
TriangleMesh makeBumpyGrid(int n, float size);
// Quads per side giving the triangle count nearest to `triangles` (at least 1).
int gridSideFor(int triangles);

// `count` triangles, facing down (−z), in a square grid of cells at height z, total area `area`.
TriangleMesh makeEmitterGrid(int count, float area, float z);

// Shapes "floor" (material "floor"), "occluder" (material "occluder") and "lights"; finalized.
Scene makeScalingScene(const SceneSize& size);

}  // namespace psdr::scaling
