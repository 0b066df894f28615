#include <psdr/integrators/pipeline/reservoir_history.h>

#include <algorithm>
#include <psdr/core/error.h>
#include <psdr/core/resources.h>

namespace psdr {

ReservoirHistory::ReservoirHistory(std::span<const size_t> viewSlots)
    : keptEdges_(viewSlots.size()), pendingInterior_(viewSlots.size()), pendingEdges_(viewSlots.size()) {
    offsets_.push_back(0);
    for (const size_t slots : viewSlots) offsets_.push_back(offsets_.back() + slots);
    interior_ = ReservoirStore(offsets_.back());
}

namespace {

// The interior slots of the given cameras (pixels × spp each), after checking that the history
// holds them twice (kept and pending) beside the largest camera's film.
std::vector<size_t> checkedSlots(const Scene& scene, std::span<const Camera> cameras, int spp) {
    std::vector<size_t> slots;
    double bytes = 0.0, film = 0.0;
    for (const Camera& camera : cameras) {
        slots.push_back(size_t(camera.width()) * size_t(camera.height()) * size_t(spp));
        bytes += 2.0 * double(slots.back()) * double(sizeof(StoredReservoir));
        film = std::max(film, filmBytes(camera, spp, false));
    }
    const std::string what = cameras.size() == 1
                                 ? filmDescription(cameras[0], spp)
                                 : std::to_string(cameras.size()) + " films at " + std::to_string(spp) + " spp";
    requireMemory(bytes + film, scene.source, "camera", what + " with its ReSTIR reservoirs");
    return slots;
}

}  // namespace

ReservoirHistory ReservoirHistory::forCamera(const Scene& scene, int camera, int spp) {
    return ReservoirHistory(checkedSlots(scene, std::span(&scene.cameras.at(size_t(camera)), 1), spp));
}

ReservoirHistory ReservoirHistory::forCameras(const Scene& scene, int spp) {
    return ReservoirHistory(checkedSlots(scene, scene.cameras, spp));
}

RenderResult ReservoirHistory::samplingPass(const GradientRenderer& renderer, const GradientOptions& options,
                                            size_t view) {
    RenderResult result = renderer.render(options, pass(view));
    if (options.termsFor(renderer.scene().parameters()).secondary)
        result.rays += fillEdgeReservoirs(renderer, options, view);
    return result;
}

uint64_t ReservoirHistory::fillEdgeReservoirs(const GradientRenderer& renderer, const GradientOptions& options,
                                              size_t view) {
    GradientOptions edgesOnly = options;
    edgesOnly.terms = GradientTerms{.secondary = true};
    return renderer.derivativeImage(0, edgesOnly, {.previousEdges = &edges_, .nextEdges = &pendingEdges_[view]}).rays;
}

void ReservoirHistory::keep(size_t view) {
    const ReservoirStore& pass = pendingInterior_[view];
    if (pass.size() != offsets_[view + 1] - offsets_[view])
        fail("", "reservoirs",
             "a pass wrote " + std::to_string(pass.size()) + " reservoirs for view " + std::to_string(view) +
                 ", which holds " + std::to_string(offsets_[view + 1] - offsets_[view]));
    if (viewCount() == 1)
        std::swap(interior_, pendingInterior_[view]);  // the view is the whole store; the pass resets its buffer
    else
        for (size_t i = 0; i < pass.size(); ++i) interior_[offsets_[view] + i] = pass[i];
    keptEdges_[view] = std::move(pendingEdges_[view]);
    pendingEdges_[view] = EdgeReservoirStore();
}

void ReservoirHistory::update(const Scene& scene, const RayTracer* madeOn) {
    interior_.update(scene, madeOn);
    size_t total = 0;
    for (const EdgeReservoirStore& view : keptEdges_) total += view.size();
    edges_.reset(total);  // keeps its memory, as the interior store does
    size_t slot = 0;
    for (const EdgeReservoirStore& view : keptEdges_)
        for (const EdgeReservoir& r : view.reservoirs()) edges_[slot++] = r;
    edges_.update(scene);
}

void ReservoirHistory::restore(std::span<const StoredReservoir> interior,
                               const std::vector<std::vector<EdgeReservoir>>& edgesPerView) {
    if (interior.size() != interior_.size() || (!edgesPerView.empty() && edgesPerView.size() != keptEdges_.size()))
        fail("", "reservoirs", "the stored reservoirs do not fit this history (slot or view count differs)");
    for (size_t i = 0; i < interior.size(); ++i) interior_[i] = interior[i];
    for (size_t v = 0; v < edgesPerView.size(); ++v) {
        keptEdges_[v] = EdgeReservoirStore(edgesPerView[v].size());
        for (size_t i = 0; i < edgesPerView[v].size(); ++i) keptEdges_[v][i] = edgesPerView[v][i];
    }
}

}  // namespace psdr
