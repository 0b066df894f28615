// Scene parameters: named blocks of scene state that gradients are taken with respect to (the
// parameter names of docs/design.md). Each block owns a range of global parameter indices into one
// flat gradient vector; reading and writing a block goes straight to the scene's storage.
#pragma once
#include <span>
#include <string>
#include <vector>
#include <psdr/ad/param.h>
#include <psdr/core/scene.h>

namespace psdr {

enum class ParameterKind {
    Albedo,        // <material>.albedo: 3 scalars (constant) or 3 per texel (texture, row-major RGB)
    Radiance,      // <shape>.radiance: emitter radiance, 3 scalars
    Vertices,      // <shape>.vertices: object-space vertex positions, 3 per vertex
    Translate,     // <shape>.translate: 3 scalars
    Rotate,        // <shape>.rotate: the angle about the transform's axis, in degrees, 1 scalar
    Scale,         // <shape>.scale: 3 scalars
    Displacement,  // <shape>.displacement: 1 height per vertex along its start normal (object space)
};

struct Parameter {
    std::string name;
    ParameterKind kind;
    int target;           // material index (Albedo) or shape index (all others)
    ad::ParamIndex base;  // first global index
    uint32_t count;       // number of scalars

    bool movesGeometry() const { return kind != ParameterKind::Albedo && kind != ParameterKind::Radiance; }
};

// The parameter a selector is part of: "box.translate.x" → "box.translate", "paint.albedo[3].r" →
// "paint.albedo", "box.translate.w" → "box.translate" (scalarIndex then says that w is not a
// component). A selector without a parameter kind after a dot is returned unchanged.
std::string parameterBlockOf(const std::string& selector);

class ParameterSet {
public:
    ParameterSet() = default;
    // Selects parameters by name (e.g. "paint.albedo", "box.translate"); throws psdr::Error naming
    // `source` and the unknown name or the impossible choice (rotate of a matrix transform, …).
    ParameterSet(const Scene& scene, const std::vector<std::string>& names, const std::string& source = "--param");

    const std::vector<Parameter>& parameters() const { return parameters_; }
    uint32_t size() const { return size_; }
    bool empty() const { return parameters_.empty(); }
    bool movesGeometry() const;  // any parameter that moves vertices (needs boundary terms)
    const Parameter* find(const std::string& name) const;
    // The block that holds global scalar `index` (which must be below size()).
    const Parameter& owner(ad::ParamIndex index) const;

    std::vector<float> values(const Scene& scene) const;
    // Fails, naming `source` and the block, when global scalar `index` cannot take `value`: it
    // must be finite, and radiance and albedo must not be negative.
    void checkValue(ad::ParamIndex index, float value, const std::string& source) const;
    // Writes values into the scene; call Scene::updateGeometry() (and refit, rebuild light
    // tables) afterwards when movesGeometry(). DifferentiableScene::setParameterValues
    // (geometry/differentiable_scene.h) does all of it.
    void setValues(Scene& scene, std::span<const float> values) const;

    // One scalar for `grad`: NAME, NAME.x|y|z|r|g|b, NAME[i].c for vertices and texels, NAME[i]
    // for displacement heights. Errors say what the selector may be (components, index range).
    ad::ParamIndex scalarIndex(const std::string& selector) const;

    // Global index of the first scalar of a block, or kNoParam when not selected.
    ad::ParamIndex base(ParameterKind kind, int target) const;

private:
    std::vector<Parameter> parameters_;
    uint32_t size_ = 0;
};

}  // namespace psdr
