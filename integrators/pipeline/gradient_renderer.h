// The gradient pipeline (paper Algorithms 4-7; with ReSTIR, reuse from the stores the caller
// passes in): a non-differentiable sampling pass renders I; the caller's loss gives ∂L/∂I; a
// differentiable pass replays the same paths (same random-number keys, so nothing is stored per
// sample and memory does not grow with spp) and back-propagates each path's material-form
// contribution, and the selected boundary terms, into dL/dθ.
#pragma once
#include <optional>
#include <vector>
#include <psdr/geometry/differentiable_scene.h>
#include <psdr/integrators/forward/forward_renderer.h>
#include <psdr/integrators/reparam/reparam_options.h>
#include <psdr/integrators/secondary_boundary/shadow_edge_sampler.h>

namespace psdr {

// Which terms of dL/dθ (Eq. 9/12) to estimate; built with designated initialisers, e.g.
// GradientTerms{.interior = true, .secondary = true}.
struct GradientTerms {
    bool interior = false;
    bool primary = false;    // primary boundary: silhouettes against their background (§5.1)
    bool pixel = false;      // pixel boundary: material crossing pixel borders (§6)
    bool secondary = false;  // secondary boundary: shadow edges on emitters (§5.2)

    static constexpr GradientTerms all() {
        return {.interior = true, .primary = true, .pixel = true, .secondary = true};
    }
    bool anyBoundary() const { return primary || pixel || secondary; }
    bool operator==(const GradientTerms&) const = default;
};

// Adds the term called `name` (interior, primary, pixel, secondary; "all" selects every one) to
// `terms`; false for an unknown name.
bool selectGradientTerm(GradientTerms& terms, const std::string& name);
// The terms whose sum is the whole derivative: every term when a parameter moves geometry, the
// interior alone otherwise (a texture or a radiance moves no edge, so its boundary terms vanish).
GradientTerms neededGradientTerms(const ParameterSet& parameters);

// How visibility derivatives are estimated: edge sampling (the primary, pixel and secondary boundary
// terms) or the reparameterised interior of Loubet et al. 2019 (integrators/reparam/), which
// replaces them.
enum class VisibilityMethod { Edge, Reparam };

// The sampling and differentiable passes draw paths with the same options as a forward render;
// boundary terms add their own sample counts (0: pixel count × spp).
struct GradientOptions : RenderOptions {
    GradientOptions() = default;
    // Implicit: every forward-render option set is a gradient option set with the default terms.
    GradientOptions(const RenderOptions& render, std::optional<GradientTerms> t = {})
        : RenderOptions(render), terms(t) {}
    // Unset (the default): the terms the parameters need, so that the estimate is the whole
    // derivative. Set it to estimate a chosen subset.
    std::optional<GradientTerms> terms;
    int primarySamples = 0;
    int pixelSamples = 0;
    int secondarySamples = 0;
    EdgeGuideOptions edgeGuide;  // Eq. 27 edge importance sampling (ReSTIR with edge reservoirs)
    VisibilityMethod visibility = VisibilityMethod::Edge;  // --boundary edge|reparam
    ReparamOptions reparam;

    // `terms`, or the terms `parameters` need when it is unset.
    GradientTerms termsFor(const ParameterSet& parameters) const {
        return terms.value_or(neededGradientTerms(parameters));
    }
};

// The reservoir state one pass reads and writes (Algorithm 4, lines 3-19; Algorithm 6): it reuses
// the interior and edge reservoirs of `previous`/`previousEdges` and writes its own to
// `next`/`nextEdges`. A null pointer reuses or keeps nothing. ReservoirHistory hands these out.
// `choices` hands the sampling pass's per-sample choices to the differentiable pass: render()
// writes them, and backward() replays them instead of drawing the paths again (and so redoing
// the reuse), when they were made for the same pass context.
struct ReservoirPass {
    const ReservoirStore* previous = nullptr;
    const EdgeReservoirStore* previousEdges = nullptr;
    ReservoirStore* next = nullptr;
    EdgeReservoirStore* nextEdges = nullptr;
    PathChoices* choices = nullptr;
};

struct GradientResult {
    std::vector<double> gradient;  // dL/dθ, one entry per parameter scalar
    uint64_t rays = 0;
    uint64_t nonFinite = 0;  // paths dropped because their value or gradient was not finite
    double seconds = 0.0;
};

class GradientRenderer {
public:
    explicit GradientRenderer(const DifferentiableScene& scene) : scene_(scene) {}
    const DifferentiableScene& scene() const { return scene_; }

    // The sampling pass: the image I that the loss is evaluated on. With ReSTIR, reservoirs are
    // reused from reservoirs.previous and this step's are written to reservoirs.next; the samples'
    // choices to reservoirs.choices.
    RenderResult render(const RenderOptions& options, ReservoirPass reservoirs = {}) const;
    // dL/dθ for ∂L/∂I = adjoint: the interior term (Eq. 13 by Eq. 16) and the selected boundary
    // terms (EstimateGradient of Algorithm 7). reservoirs.previous must be the store the sampling
    // pass reused from, so that the replay draws the same paths; the secondary boundary reuses
    // previousEdges and writes this step's edge reservoirs to nextEdges (Algorithm 6). The
    // interior reservoirs are the sampling pass's: `next` is not written. With reservoirs.choices
    // made by render() over the same options, the camera paths are replayed from them, which gives
    // the same dL/dθ bit for bit without tracing or resampling them.
    GradientResult backward(const Image& adjoint, const GradientOptions& options, ReservoirPass reservoirs = {}) const;
    // dI/dθ_k per pixel (the selected terms), for derivative images and tests; the replay also
    // yields this step's reservoirs, written to `next` (and `nextEdges`) when given.
    RenderResult derivativeImage(ad::ParamIndex k, const GradientOptions& options, ReservoirPass reservoirs = {}) const;

private:
    const DifferentiableScene& scene_;
};

}  // namespace psdr
