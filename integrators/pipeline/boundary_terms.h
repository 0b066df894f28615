// The boundary terms of the gradient pipeline (Algorithm 7, lines 4-5): the primary and pixel
// boundaries (reusing the interior reservoirs, Algorithm 5) and the secondary boundary (with its
// own edge reservoirs, Algorithm 6). Each samples its discontinuity points without
// differentiation; the gradient renderer's sink then records each point's BoundaryEstimator
// contribution on the tape and sweeps it with its detached weight.
#pragma once
#include <functional>
#include <psdr/geometry/differentiable_scene.h>
#include <psdr/integrators/boundary/boundary_sample.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>
#include <psdr/integrators/pipeline/tape_sink.h>
#include <psdr/reservoir/edge_reservoir_store.h>

namespace psdr {

// The number of sample chunks the boundary pass draws: 0 when no selected boundary term applies.
size_t boundaryChunks(const DifferentiableScene& scene, const GradientOptions& options);

// Draws the selected boundary samples (primary, pixel, secondary, in that order) in fixed chunks
// with deterministic keys, and hands each to visit(chunk, sample): all samples of one chunk on one
// worker, in index order (they are drawn in a coherent order, and kept until their chunk's turn). The primary and pixel boundaries reuse reservoirs.previous; the
// secondary boundary reuses previousEdges and, with RIS or ReSTIR, writes this pass's edge
// reservoirs to nextEdges (slot = sample index; their positions and k-d tree are made by
// EdgeReservoirStore::update, which ReservoirHistory::update runs before they are reused).
// `adjoint`, when given, guides the secondary boundary's choice of shadow edges.
PassStatistics sampleBoundaries(const DifferentiableScene& scene, const GradientOptions& options,
                                ReservoirPass reservoirs, const Image* adjoint,
                                const std::function<void(size_t chunk, const BoundarySample& sample)>& visit);

// Where a boundary sample's motion lands: each of its pixels, weighted by ±Δf/pdf.
inline SampleFootprint footprint(const BoundarySample& b) {
    return {{b.pixels[0], b.pixels[1]}, {b.radiance * b.signs[0], b.radiance * b.signs[1]}};
}

}  // namespace psdr
