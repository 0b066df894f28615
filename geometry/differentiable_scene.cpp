#include <psdr/geometry/differentiable_scene.h>

#include <cmath>
#include <psdr/core/error.h>

namespace psdr {

DifferentiableScene::DifferentiableScene(Scene scene, const std::vector<std::string>& parameterNames)
    : scene_(std::move(scene)), parameters_(scene_, parameterNames) {
    // Displacement parameters need their base positions and directions before they are read.
    for (const Parameter& p : parameters_.parameters())
        if (p.kind == ParameterKind::Displacement) scene_.shapes[size_t(p.target)].mesh.enableDisplacement();
    tracer_ = std::make_unique<RayTracer>(scene_);
    lights_ = std::make_unique<LightSampler>(scene_);
    geometry_ = std::make_unique<DifferentiableGeometry>(scene_, parameters_);
    // Every shape's edges: a static occluder's silhouette still moves relative to a moving
    // background or receiver.
    if (parameters_.movesGeometry()) {
        std::vector<uint32_t> shapes(scene_.shapes.size());
        for (uint32_t s = 0; s < shapes.size(); ++s) shapes[s] = s;
        edges_ = buildEdges(scene_, shapes);
    }
}

void DifferentiableScene::keepPreviousGeometry() {
    if (parameters_.movesGeometry() && !previousTracer_) previousTracer_ = std::make_unique<RayTracer>(scene_);
}

void DifferentiableScene::setParameterValues(std::span<const float> values) {
    if (values.size() != parameters_.size())
        fail("", "parameters", "expected " + std::to_string(parameters_.size()) + " values");
    for (size_t i = 0; i < values.size(); ++i) parameters_.checkValue(ad::ParamIndex(i), values[i], "parameters");
    if (previousTracer_) previousTracer_->updateGeometry();  // still the old positions
    parameters_.setValues(scene_, values);
    bool lightsChanged = false;
    for (const Parameter& p : parameters_.parameters())
        lightsChanged = lightsChanged || p.kind == ParameterKind::Radiance ||
                        (p.movesGeometry() && scene_.shapes[size_t(p.target)].emitter >= 0);
    if (parameters_.movesGeometry()) {
        scene_.updateGeometry();
        tracer_->updateGeometry();
    }
    if (lightsChanged) lights_ = std::make_unique<LightSampler>(scene_);
    // Bindings hold the constant transform parts of each shape: rebuild them with the geometry.
    if (parameters_.movesGeometry()) geometry_ = std::make_unique<DifferentiableGeometry>(scene_, parameters_);
}

}  // namespace psdr
