// What every sampler of one pass shares: how light is sampled at the shading point, how many
// camera samples a pixel gets, and the keys of the pass's random numbers. Every pass over the same
// context draws the same samples: the gradient pipeline's differentiable pass replays its sampling
// pass this way, and the boundary samplers key their streams by it.
#pragma once
#include <cstdint>

#include <psdr/integrators/forward/direct_ris.h>

namespace psdr {

// How a pass samples light at the shading point: PT (Appendix B.1), RIS (B.2) or RIS with
// spatiotemporal reuse (ReSTIR, §4).
enum class Method { PT, RIS, ReSTIR };

struct PassContext {
    Method method = Method::RIS;
    RisOptions ris;
    int spp = 16;
    int antithetic = 0;  // 0, or 2 / 4 camera rays mirrored about the pixel centre sharing random numbers (§6)
    uint64_t seed = 1;
    uint64_t frame = 0;  // part of every random-number key (successive frames differ)
    int camera = 0;      // index into Scene::cameras, part of every key
    bool showProgress = true;

    // The same samples: everything but the progress display agrees.
    bool drawsLike(const PassContext& o) const {
        return method == o.method && ris == o.ris && spp == o.spp && antithetic == o.antithetic && seed == o.seed &&
               frame == o.frame && camera == o.camera;
    }
};

}  // namespace psdr
