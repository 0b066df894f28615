// What ReSTIR carries from one pass to the next (paper Algorithms 4 and 6-8): the interior
// reservoirs of every view's camera paths ("resvr") and the edge reservoirs of the secondary
// boundary ("edgeResvr"), kept on surfaces and re-evaluated on the current geometry between
// passes. Frame sequences hold one view; a multi-view optimisation holds one per camera, and the
// views outside a mini-batch forward their reservoirs unchanged (Algorithm 8).
//
// A pass reads the stores through pass(view) and writes the view's new reservoirs beside them;
// keep(view) takes them into the history and update() makes the history the next pass's
// previous state. Nothing a pass writes is seen by another pass before update().
#pragma once
#include <span>
#include <vector>
#include <psdr/integrators/pipeline/gradient_renderer.h>

namespace psdr {

class ReservoirHistory {
public:
    // An empty history: passes reuse nothing and keep nothing (PT, RIS).
    ReservoirHistory() = default;
    // One view per entry, with that many interior slots (pixels × spp of its camera).
    explicit ReservoirHistory(std::span<const size_t> viewSlots);
    // One view, camera `camera` of `scene`, with pixels × spp slots.
    static ReservoirHistory forCamera(const Scene& scene, int camera, int spp);
    // One view per camera of `scene`, each with pixels × spp slots.
    static ReservoirHistory forCameras(const Scene& scene, int spp);
    // Both fail up front, naming the scene's camera, when the history (its kept and its pending
    // reservoirs) and a pass's film would not fit in the available memory.

    size_t viewCount() const { return pendingInterior_.size(); }
    size_t slotCount() const { return interior_.size(); }
    const ReservoirStore& interior() const { return interior_; }
    const EdgeReservoirStore& edges() const { return edges_; }

    // The state of a pass of `view`: reuse from the history, write this pass's reservoirs for
    // keep(view). reuseOnly() reads the history and writes nothing (snapshots, a decorrelated loss).
    ReservoirPass pass(size_t view) { return {&interior_, &edges_, &pendingInterior_[view], &pendingEdges_[view]}; }
    ReservoirPass reuseOnly() const {
        return viewCount() ? ReservoirPass{&interior_, &edges_, nullptr, nullptr} : ReservoirPass{};
    }

    // A sampling-only pass of `view` (burn-in, §7): the image with reuse, and the view's edge
    // reservoirs when the secondary term is estimated (fillEdgeReservoirs).
    RenderResult samplingPass(const GradientRenderer& renderer, const GradientOptions& options, size_t view);
    // The view's edge reservoirs from a secondary-only derivative pass whose image is discarded:
    // the edge reservoirs are a by-product of the secondary boundary, which burn-in does not run.
    uint64_t fillEdgeReservoirs(const GradientRenderer& renderer, const GradientOptions& options, size_t view);

    // Takes the reservoirs the last pass of `view` wrote into the history (replacing the view's).
    void keep(size_t view);
    // updateReservoirs of Algorithm 7 on both stores: re-evaluates them on the scene's current
    // geometry. `madeOn`, when given, traces the geometry the reservoirs were made on (the previous
    // one, after a parameter update): their targets stay there (§3.2).
    void update(const Scene& scene, const RayTracer* madeOn);

    // The kept state, for checkpoints; restore() sets it back (sizes must be the history's).
    std::span<const StoredReservoir> interiorReservoirs() const { return interior_.reservoirs(); }
    const std::vector<EdgeReservoirStore>& keptEdges() const { return keptEdges_; }
    void restore(std::span<const StoredReservoir> interior,
                 const std::vector<std::vector<EdgeReservoir>>& edgesPerView);

private:
    ReservoirStore interior_;  // all views, view v in [offsets_[v], offsets_[v + 1])
    std::vector<size_t> offsets_;
    EdgeReservoirStore edges_;  // the views' kept edge reservoirs, joined
    std::vector<EdgeReservoirStore> keptEdges_;
    std::vector<ReservoirStore> pendingInterior_;  // what the last pass of each view wrote
    std::vector<EdgeReservoirStore> pendingEdges_;
};

}  // namespace psdr
