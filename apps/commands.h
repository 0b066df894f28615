// The psdr-restir subcommands: their arguments (filled by CLI11 in main.cpp) and entry points.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <psdr/integrators/forward/path_sample.h>

namespace psdr::cli {

// Options shared by render and grad.
struct CommonArgs {
    std::string scene, output, method = "ris", stats;
    int spp = 16, candidates = 8, threads = 0, camera = 0;
    uint64_t seed = 1;
    bool targetVisibility = true;
    // Successive frames with temporal reuse.
    int frames = 1, burnIn = 0;
    std::string animate, meanOut;
    // ReSTIR neighbour search and confidence cap: the library's defaults.
    int neighbours = RestirOptions{}.neighbours.count;
    float radius = RestirOptions{}.neighbours.radius, normalThreshold = RestirOptions{}.neighbours.normalThreshold,
          confidenceCap = RestirOptions{}.confidenceCap;
    std::string reuseWeights = "pairwise";
    // Film size "WxH" (empty: the scene's) and Mitsuba XML defaults "NAME=VALUE" (-D).
    std::string resolution;
    std::vector<std::string> defines;
    std::vector<std::string> given;  // the long names of the options on the command line
};

struct RenderArgs : CommonArgs {};

struct GradArgs : CommonArgs {
    std::string param, terms = "default";
    int primarySamples = 0, pixelSamples = 0, secondarySamples = 0;  // 0: pixel count × spp
    double edgeEpsilon = 0.1;                                        // ε of Eq. 27 (fraction of samples by length)
    bool noEdgeGuide = false;                                        // secondary edges by length only
    int antithetic = 0;
    bool independentNeighbours = false;  // antithetic paths search their own neighbours
    double fd = 0.0;                     // > 0: central finite differences with this step instead of AD
    std::string boundary = "edge";       // edge | reparam (Loubet et al. 2019)
    int reparamRays = 4;                 // auxiliary rays per reparameterised integral
    float reparamKappa = 1000.0f;        // vMF concentration of the convolution (§4.2)
    // The false-colour picture (docs/cli.md): its range (0: the robust scale of the image), the
    // map (auto: one-sided for an image of one sign) and the dimmed forward image underneath.
    double scale = 0.0;
    std::string colormap = "auto";
    bool context = false;
};

// optimize CONFIG.json -o OUTDIR [--resume | --overwrite] (docs/optimize.md).
struct OptimizeArgs {
    std::string config, output;
    bool resume = false;
    bool overwrite = false;  // replace a previous run's outputs in OUTDIR
    int threads = 0;
    std::string resolution;            // overrides the config's "resolution"
    std::vector<std::string> defines;  // added to the config's "defines"
};

int runRender(const RenderArgs& args);
int runGrad(const GradArgs& args);
int runOptimize(const OptimizeArgs& args);

}  // namespace psdr::cli
