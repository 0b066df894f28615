#include <psdr/integrators/pipeline/gradient_renderer.h>

#include <psdr/core/error.h>
#include <psdr/core/resources.h>
#include <psdr/integrators/interior/interior_estimator.h>
#include <psdr/integrators/pipeline/boundary_terms.h>
#include <psdr/integrators/pipeline/tape_sink.h>
#include <psdr/integrators/reparam/reparam_estimator.h>

namespace psdr {

bool selectGradientTerm(GradientTerms& terms, const std::string& name) {
    if (name == "interior") terms.interior = true;
    else if (name == "primary")
        terms.primary = true;
    else if (name == "pixel")
        terms.pixel = true;
    else if (name == "secondary")
        terms.secondary = true;
    else if (name == "all")
        terms = GradientTerms::all();
    else
        return false;
    return true;
}

namespace {

// The differentiable pass, run with either sink (tape_sink.h): the camera paths carry the interior
// term (or the reparameterised estimate, which holds the visibility derivatives as well) and, when
// reservoirs.next is given, this step's reservoirs; the boundary samples carry the selected
// boundary terms. Both replay the sampling pass's paths (same keys, same reservoirs.previous).
template <class Sink>
PassStatistics differentiate(const DifferentiableScene& ds, const GradientOptions& options, ReservoirPass reservoirs,
                             Sink& sink, const char* label) {
    const Scene& scene = ds.scene();
    const Camera& camera = scene.cameras.at(size_t(options.camera));
    const ContributionContext ctx{scene, ds.geometry(), ds.parameters(), camera};
    const bool interior = options.termsFor(ds.parameters()).interior;
    // Reparameterised when selected and something moves (otherwise the interior term is the whole
    // derivative and there is no visibility to reparameterise).
    std::optional<ReparamEstimator> reparam;
    if (options.visibility == VisibilityMethod::Reparam && ds.parameters().movesGeometry())
        reparam.emplace(ds, options, options.reparam);
    PassStatistics stats;
    if (interior || reservoirs.next) {
        const InteriorEstimator material(ctx);
        const size_t tilesX = size_t((camera.width() + kSampleTile - 1) / kSampleTile);
        const size_t tiles = tilesX * size_t((camera.height() + kSampleTile - 1) / kSampleTile);
        const float perSample = 1.0f / float(options.spp);
        if (reservoirs.next)
            reservoirs.next->reset(size_t(camera.width()) * size_t(camera.height()) * size_t(options.spp));
        sink.beginPass(tiles, true);
        const auto visit = [&](int x, int y, int s, const PathSample& path) {
            const int pixel = y * camera.width() + x;
            if (reservoirs.next) (*reservoirs.next)[size_t(pixel) * size_t(options.spp) + size_t(s)] = path.reservoir;
            if (!interior) return;
            const CameraSample sample{x, y, s, path};
            const SampleFootprint at{{pixel, -1}, {Color(perSample), Color(0.0f)}};
            const size_t tile = size_t(y / kSampleTile) * tilesX + size_t(x / kSampleTile);
            if (reparam) sink(tile, at, *reparam, sample);
            else if (material.contributes(path))
                sink(tile, at, material, sample);
        };
        // The sampling pass's own paths when it handed them over (and none are to be stored).
        if (reservoirs.choices && !reservoirs.next && reservoirs.choices->madeFor(options))
            replayPaths(camera, *reservoirs.choices, options.spp, visit);
        else
            stats = samplePaths(PathSampler{scene, ds.tracer(), ds.lights(), reservoirs.previous, options.restir},
                                options, label, visit);
        sink.endPass();
    }
    if (reparam) {
        stats.rays += reparam->rays();
        return stats;
    }
    const BoundaryEstimator boundary(ctx);
    sink.beginPass(boundaryChunks(ds, options));
    stats += sampleBoundaries(ds, options, reservoirs, sink.adjoint(),
                              [&](size_t chunk, const BoundarySample& b) { sink(chunk, footprint(b), boundary, b); });
    sink.endPass();
    return stats;
}

}  // namespace

GradientTerms neededGradientTerms(const ParameterSet& parameters) {
    const bool moves = parameters.movesGeometry();
    return GradientTerms{.interior = true, .primary = moves, .pixel = moves, .secondary = moves};
}

RenderResult GradientRenderer::render(const RenderOptions& options, ReservoirPass reservoirs) const {
    return ForwardRenderer(scene_.scene(), scene_.tracer(), scene_.lights())
        .render(options, reservoirs.previous, reservoirs.next, reservoirs.choices);
}

GradientResult GradientRenderer::backward(const Image& adjoint, const GradientOptions& options,
                                          ReservoirPass reservoirs) const {
    const Camera& camera = scene_.scene().cameras.at(size_t(options.camera));
    if (adjoint.width() != camera.width() || adjoint.height() != camera.height())
        fail("", "adjoint", "the adjoint image size differs from the camera's film");
    Timer timer;
    GradientSink sink(adjoint, scene_.parameters().size());
    reservoirs.next = nullptr;  // the interior reservoirs are the sampling pass's
    const PassStatistics stats = differentiate(scene_, options, reservoirs, sink, "gradient");
    GradientResult result;
    result.gradient = std::move(sink.gradient());
    result.rays = stats.rays;
    result.nonFinite = stats.nonFinite + sink.nonFinite();
    result.seconds = timer.seconds();
    return result;
}

RenderResult GradientRenderer::derivativeImage(ad::ParamIndex k, const GradientOptions& options,
                                               ReservoirPass reservoirs) const {
    const Camera& camera = scene_.scene().cameras.at(size_t(options.camera));
    requireMemory(filmBytes(camera, options.spp, reservoirs.next != nullptr), scene_.scene().source, "camera",
                  filmDescription(camera, options.spp));
    Timer timer;
    DerivativeSink sink(k, camera.width(), camera.height());
    const PassStatistics stats = differentiate(scene_, options, reservoirs, sink, "derivative");
    RenderResult result;
    result.image = sink.image();
    result.rays = stats.rays;
    result.reuseSeconds = double(stats.reuseNanoseconds) * 1e-9;
    result.nonFinite = stats.nonFinite + sink.nonFinite();
    result.seconds = timer.seconds();
    return result;
}

}  // namespace psdr
