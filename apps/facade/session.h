// The library's front door: a scene loaded for differentiation, its parameters by name, and the
// two passes of a gradient step (render, then backward with the loss's dL/dI), in the form a
// research program or a Python binding drives them. What Mitsuba gives as load_file / load_dict,
// traverse and render / backward.
//
//     psdr::Session session = psdr::Session::fromFile("box.json", {"box.translate"});
//     psdr::Image image = session.render();
//     psdr::ParameterGradients dL = session.backward(lossGradient(image));
//     std::span<float> t = session.parameter("box.translate");   // edit in place ...
//     t[0] -= 0.1f * float(dL["box.translate"][0]);
//     session.update();                                          // ... then apply
//
// The options default to the whole derivative: every term the parameters need (GradientOptions).
// With ReSTIR (Method::ReSTIR) the session carries the reservoirs from one step to the next,
// re-evaluated on the new geometry after update(), so successive steps reuse samples (Algorithm 7).
#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>
#include <psdr/core/image.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/geometry/differentiable_scene.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>
#include <psdr/integrators/pipeline/reservoir_history.h>

namespace psdr {

// dL/dθ of one backward pass, by parameter name (each a span over that parameter's scalars, in
// the order of its values) or as one flat vector. Names are looked up in the session's parameter
// set, so the session must outlive it.
class ParameterGradients {
public:
    ParameterGradients(const ParameterSet& parameters, std::vector<double> flat)
        : parameters_(&parameters), flat_(std::move(flat)) {}
    std::span<const double> operator[](std::string_view name) const;
    std::span<const double> all() const { return flat_; }

private:
    const ParameterSet* parameters_;
    std::vector<double> flat_;
};

class Session {
public:
    // A scene file (scene JSON, glTF or Mitsuba XML) and the parameters to differentiate
    // ("paint.albedo", "box.translate", …; docs/gradients.md). Throws psdr::Error naming the file
    // and field, or the unknown parameter with the names the scene has.
    static Session fromFile(const std::filesystem::path& scene, const std::vector<std::string>& parameters,
                            const SceneLoadOptions& load = {});
    // Scene JSON held in memory, its relative file names taken from `directory`.
    static Session fromJson(std::string_view json, const std::vector<std::string>& parameters,
                            const std::filesystem::path& directory = std::filesystem::current_path());
    Session(Scene scene, const std::vector<std::string>& parameters);
    Session(Session&&) noexcept;
    Session& operator=(Session&&) noexcept;
    ~Session();

    const Scene& scene() const;
    const DifferentiableScene& differentiable() const { return *scene_; }

    // Parameters by name: the names as selected, and each one's values as a span that may be
    // edited in place. Edits take effect at update(), which checks them (finite; albedo and
    // radiance not negative) and refits the geometry they move.
    const std::vector<std::string>& parameterNames() const { return names_; }
    std::span<float> parameter(std::string_view name);
    std::span<const float> parameter(std::string_view name) const;
    // Its values as an array: {height, width, 3} for a texture's albedo, {vertices, 3} for
    // vertices, {vertices} for displacement heights, {1} for a rotation angle, {3} otherwise.
    std::vector<size_t> parameterShape(std::string_view name) const;
    std::span<float> parameters() { return values_; }  // all of them, in ParameterSet order
    std::span<const float> parameters() const { return values_; }
    void update();

    // The sampling pass: the image the loss is evaluated on. `options.frame` is ignored: the
    // session numbers its passes so that every step draws new samples.
    Image render(const GradientOptions& options = {});
    // dL/dθ for the loss gradient dL/dI of the last render(), with the same options: the pass
    // replays that render's samples, so both see the same paths.
    ParameterGradients backward(const Image& lossGradient, const GradientOptions& options = {});
    // dI/dθ of one scalar ("box.translate.x", "paint.albedo[3].g") per pixel, with the terms
    // `options` selects (all that the parameter needs by default).
    Image derivative(const std::string& scalar, const GradientOptions& options = {}) const;

private:
    const Parameter& find(std::string_view name) const;
    GradientOptions passOptions(const GradientOptions& options) const;

    std::unique_ptr<DifferentiableScene> scene_;
    std::vector<std::string> names_;
    std::vector<float> values_;  // staged by parameter(); written to the scene by update()
    ReservoirHistory history_;   // ReSTIR's reservoirs between steps (empty until a ReSTIR pass)
    int historyCamera_ = -1;     // the camera and spp the history was made for
    int historySpp_ = 0;
    bool pending_ = false;  // the last ReSTIR pass's reservoirs are not in the history yet
    PathChoices choices_;   // the last render's samples, replayed by backward()
    uint64_t frame_ = 0;    // passes so far: the random stream of the next one
    bool rendered_ = false;
};

}  // namespace psdr
