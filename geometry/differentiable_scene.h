// A scene prepared for differentiation: the scene, its ray tracer and light tables, the selected
// parameters and their material-form geometry, kept consistent when parameters change (only as
// much is rebuilt as the change needs: texture/radiance updates touch no geometry).
#pragma once
#include <memory>
#include <span>
#include <psdr/core/light_sampler.h>
#include <psdr/core/parameters.h>
#include <psdr/geometry/differentiable_geometry.h>
#include <psdr/geometry/mesh_edges.h>
#include <psdr/geometry/ray_tracer.h>

namespace psdr {

class DifferentiableScene {
public:
    DifferentiableScene(Scene scene, const std::vector<std::string>& parameterNames);
    // The tracer, light tables and geometry point into the scene: not copyable or movable.
    DifferentiableScene(const DifferentiableScene&) = delete;
    DifferentiableScene& operator=(const DifferentiableScene&) = delete;

    const Scene& scene() const { return scene_; }
    const RayTracer& tracer() const { return *tracer_; }
    // The geometry before the last setParameterValues (the current one before any, and always
    // unless keepPreviousGeometry was called): where the reservoirs of the previous step were made.
    const RayTracer& previousTracer() const { return previousTracer_ ? *previousTracer_ : *tracer_; }
    // From now on keep a tracer over the geometry before each update, for ReSTIR's reuse on the
    // geometry the reservoirs were made on (§3.2); costs one BVH refit per update. Does nothing
    // when no parameter moves geometry.
    void keepPreviousGeometry();
    const LightSampler& lights() const { return *lights_; }
    const ParameterSet& parameters() const { return parameters_; }
    const DifferentiableGeometry& geometry() const { return *geometry_; }
    // Every shape's welded edges (the topology never changes; empty when no parameter moves
    // geometry, since then no boundary term exists).
    std::span<const MeshEdge> edges() const { return edges_; }

    std::vector<float> parameterValues() const { return parameters_.values(scene_); }
    // Writes new values; refits the BVH when geometry moved, rebuilds the light tables when an
    // emitter moved or changed radiance. Throws psdr::Error on non-finite values.
    void setParameterValues(std::span<const float> values);

private:
    Scene scene_;
    ParameterSet parameters_;
    std::unique_ptr<RayTracer> tracer_;
    std::unique_ptr<RayTracer> previousTracer_;  // only after keepPreviousGeometry()
    std::unique_ptr<LightSampler> lights_;
    std::unique_ptr<DifferentiableGeometry> geometry_;
    std::vector<MeshEdge> edges_;
};

}  // namespace psdr
