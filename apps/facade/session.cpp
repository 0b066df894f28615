#include <psdr/apps/facade/session.h>

#include <psdr/core/error.h>
#include <psdr/core/suggest.h>

namespace psdr {
namespace {

// The selected parameter called `name`, or an error listing the selected names.
const Parameter& selected(const ParameterSet& parameters, std::string_view name) {
    if (const Parameter* p = parameters.find(std::string(name))) return *p;
    std::vector<std::string> names;
    for (const Parameter& p : parameters.parameters()) names.push_back(p.name);
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    fail("", std::string(name),
         "not a selected parameter" + didYouMean(std::string(name), names) +
             " (selected: " + (list.empty() ? "none" : list) + ")");
}

}  // namespace

std::span<const double> ParameterGradients::operator[](std::string_view name) const {
    const Parameter& p = selected(*parameters_, name);
    return std::span<const double>(flat_).subspan(p.base, p.count);
}

Session Session::fromFile(const std::filesystem::path& scene, const std::vector<std::string>& parameters,
                          const SceneLoadOptions& load) {
    return Session(loadScene(scene, load), parameters);
}

Session Session::fromJson(std::string_view json, const std::vector<std::string>& parameters,
                          const std::filesystem::path& directory) {
    return Session(loadSceneJsonText(json, directory), parameters);
}

Session::Session(Scene scene, const std::vector<std::string>& parameters)
    : scene_(std::make_unique<DifferentiableScene>(std::move(scene), parameters)), names_(parameters) {
    values_ = scene_->parameterValues();
}

Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;
Session::~Session() = default;

const Scene& Session::scene() const { return scene_->scene(); }

const Parameter& Session::find(std::string_view name) const { return selected(scene_->parameters(), name); }

std::span<float> Session::parameter(std::string_view name) {
    const Parameter& p = find(name);
    return std::span<float>(values_).subspan(p.base, p.count);
}

std::span<const float> Session::parameter(std::string_view name) const {
    const Parameter& p = find(name);
    return std::span<const float>(values_).subspan(p.base, p.count);
}

std::vector<size_t> Session::parameterShape(std::string_view name) const {
    const Parameter& p = find(name);
    switch (p.kind) {
        case ParameterKind::Albedo:
            if (const auto& texture = scene().materials[size_t(p.target)].albedo.image())
                return {size_t(texture->height()), size_t(texture->width()), 3};
            return {3};
        case ParameterKind::Vertices:
            return {p.count / 3, 3};
        case ParameterKind::Displacement:
        case ParameterKind::Rotate:
            return {p.count};
        case ParameterKind::Radiance:
        case ParameterKind::Translate:
        case ParameterKind::Scale:
            return {3};
    }
    return {p.count};
}

void Session::update() {
    scene_->setParameterValues(values_);
    if (history_.viewCount() == 0) return;
    // The last pass's reservoirs join the history, then follow the new geometry; their targets
    // stay on the geometry they were made on (§3.2).
    if (pending_) history_.keep(0);
    pending_ = false;
    history_.update(scene_->scene(), scene_->parameters().movesGeometry() ? &scene_->previousTracer() : nullptr);
}

GradientOptions Session::passOptions(const GradientOptions& options) const {
    GradientOptions pass = options;
    pass.frame = frame_;
    return pass;
}

Image Session::render(const GradientOptions& options) {
    if (options.method == Method::ReSTIR) {
        if (historyCamera_ != options.camera || historySpp_ != options.spp) {
            scene_->keepPreviousGeometry();
            history_ = ReservoirHistory::forCamera(scene_->scene(), options.camera, options.spp);
            historyCamera_ = options.camera;
            historySpp_ = options.spp;
            pending_ = false;
        } else if (pending_) {
            // Two passes over the same parameters: the last one's reservoirs become the history.
            history_.keep(0);
            history_.update(scene_->scene(), nullptr);
            pending_ = false;
        }
    }
    ++frame_;
    const GradientOptions pass = passOptions(options);
    ReservoirPass reservoirs = options.method == Method::ReSTIR ? history_.pass(0) : ReservoirPass{};
    reservoirs.choices = &choices_;
    Image image = GradientRenderer(*scene_).render(pass, reservoirs).image;
    pending_ = options.method == Method::ReSTIR;
    rendered_ = true;
    return image;
}

ParameterGradients Session::backward(const Image& lossGradient, const GradientOptions& options) {
    if (!rendered_) fail("", "backward", "needs a render() first: it differentiates the samples of the last render");
    const GradientOptions pass = passOptions(options);
    ReservoirPass reservoirs =
        options.method == Method::ReSTIR && history_.viewCount() ? history_.pass(0) : ReservoirPass{};
    reservoirs.choices = &choices_;
    return ParameterGradients(scene_->parameters(),
                              GradientRenderer(*scene_).backward(lossGradient, pass, reservoirs).gradient);
}

Image Session::derivative(const std::string& scalar, const GradientOptions& options) const {
    const ad::ParamIndex k = scene_->parameters().scalarIndex(scalar);
    return GradientRenderer(*scene_).derivativeImage(k, passOptions(options)).image;
}

}  // namespace psdr
