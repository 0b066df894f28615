// psdr-restir: the command line (docs/design.md, contract: command line). Thin: parse, load, call
// the library, write files. Every failure is one line on stderr and a non-zero exit.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <psdr/apps/cli_parse.h>
#include <psdr/apps/commands.h>
#include <psdr/core/error.h>

#ifndef PSDR_VERSION
#define PSDR_VERSION "0.0.0"
#endif

namespace {

// --resolution and -D, which change the scene as it loads (render, grad, optimize).
void addSceneOptions(CLI::App* command, std::string& resolution, std::vector<std::string>& defines) {
    command
        ->add_option("--resolution", resolution, "WIDTHxHEIGHT: film size of every camera (the field of view is kept)")
        ->check(psdr::cli::filmSize());
    command->add_option("-D", defines, "NAME=VALUE: a Mitsuba XML <default> parameter (repeatable)")
        ->check(psdr::cli::definition())
        ->allow_extra_args(false);
}

void addCommonOptions(CLI::App* command, psdr::cli::CommonArgs& args, const char* outputHelp) {
    command->add_option("scene", args.scene, "Scene file (.json, .gltf, .glb, .xml)")->required();
    command->add_option("-o,--output", args.output, outputHelp)->required();
    command->add_option("--spp", args.spp, "Samples (camera rays) per pixel")
        ->check(psdr::cli::wholeNumber(1, 1 << 20))
        ->capture_default_str();
    command
        ->add_option("--method", args.method,
                     "Light sampling: pt (B.1), ris (B.2) or restir (RIS with spatiotemporal reuse)")
        ->check(psdr::cli::oneOf({"pt", "ris", "restir"}))
        ->capture_default_str();
    command->add_option("--candidates", args.candidates, "RIS candidates M per shading point")
        ->check(psdr::cli::wholeNumber(1, 1 << 16))
        ->capture_default_str();
    command
        ->add_option("--target-visibility", args.targetVisibility,
                     "RIS target with visibility (Eq. 14: 1) or without (Eq. 17: 0)")
        ->check(psdr::cli::zeroOrOne())
        ->capture_default_str();
    command->add_option("--camera", args.camera, "Index of the scene camera")
        ->check(psdr::cli::wholeNumber(0))
        ->capture_default_str();
    command->add_option("--seed", args.seed, "Random seed (results are identical for a seed at any thread count)")
        ->check(psdr::cli::unsignedNumber())
        ->capture_default_str();
    command->add_option("--threads", args.threads, "Worker threads (0 = all cores)")
        ->check(psdr::cli::wholeNumber(0))
        ->capture_default_str();
    command->add_option("--stats", args.stats, "Write timings, ray count and peak memory as JSON");
    command->add_option("--frames", args.frames, "Successive frames, each reusing the previous frame's reservoirs")
        ->check(psdr::cli::wholeNumber(1, 1 << 20))
        ->capture_default_str();
    command
        ->add_option("--burn-in", args.burnIn, "Sampling-only frames before the first output frame (fills the store)")
        ->check(psdr::cli::wholeNumber(0))
        ->capture_default_str();
    command->add_option("--animate", args.animate, "NAME.x:DELTA: move one parameter by DELTA after every frame");
    command->add_option("--mean-out", args.meanOut, "Also write the mean over all frames to this image");
    command->add_option("--neighbours", args.neighbours, "ReSTIR: previous reservoirs merged per shading point")
        ->check(psdr::cli::wholeNumber(0, 32))
        ->capture_default_str();
    command->add_option("--radius", args.radius, "ReSTIR: neighbour search radius, in scene bounding radii")
        ->check(psdr::cli::positiveNumber())
        ->capture_default_str();
    command->add_option("--normal-threshold", args.normalThreshold, "ReSTIR: reject neighbours with n·n_i below this")
        ->check(psdr::cli::finiteNumber(-1.0, 1.0))
        ->capture_default_str();
    command->add_option("--confidence-cap", args.confidenceCap, "ReSTIR: cap on reused M, in multiples of --candidates")
        ->check(psdr::cli::positiveNumber())
        ->capture_default_str();
    command
        ->add_option("--reuse-weights", args.reuseWeights,
                     "ReSTIR: pairwise (pairwise MIS, bounded under motion), algorithm3 (the paper's Z "
                     "normalisation) or auto (pairwise when --animate moves geometry, algorithm3 otherwise)")
        ->check(psdr::cli::oneOf({"auto", "algorithm3", "pairwise"}))
        ->capture_default_str();
    addSceneOptions(command, args.resolution, args.defines);
}

// The long names of the options given to `command`, for the warnings about options that do nothing.
std::vector<std::string> givenOptions(const CLI::App& command) {
    std::vector<std::string> names;
    for (const CLI::Option* option : command.get_options())
        if (option->count() > 0 && !option->get_lnames().empty()) names.push_back("--" + option->get_lnames().front());
    return names;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"psdr-restir: physics-based differentiable rendering of direct illumination with ReSTIR"};
    app.set_version_flag("--version", std::string("psdr-restir ") + PSDR_VERSION);
    app.require_subcommand(1);

    psdr::cli::RenderArgs render;
    CLI::App* renderCmd = app.add_subcommand("render", "Render a scene to an EXR or PNG image");
    addCommonOptions(renderCmd, render, "Output image (.exr linear, .png sRGB)");

    psdr::cli::GradArgs grad;
    grad.spp = 16;
    CLI::App* gradCmd = app.add_subcommand("grad", "Derivative image dI/dθ of one scalar parameter");
    addCommonOptions(gradCmd, grad,
                     "Output derivative image: .exr (signed; the false-colour .png is written beside it) or .png (the "
                     "false-colour picture)");
    gradCmd->add_option("--param", grad.param, "NAME.x|y|z (r|g|b), NAME[i].c for vertices/texels, or NAME for rotate")
        ->required();
    gradCmd->add_option(
        "--terms", grad.terms,
        "Comma-separated: interior, primary, pixel, secondary, all (default: what the parameter needs)");
    gradCmd
        ->add_option("--primary-samples", grad.primarySamples,
                     "Primary-boundary (silhouette) samples (0: pixels × spp)")
        ->check(psdr::cli::wholeNumber(0));
    gradCmd->add_option("--pixel-samples", grad.pixelSamples, "Pixel-boundary samples (0: pixels × spp)")
        ->check(psdr::cli::wholeNumber(0));
    gradCmd
        ->add_option("--secondary-samples", grad.secondarySamples,
                     "Secondary-boundary (shadow edge) samples (0: pixels × spp)")
        ->check(psdr::cli::wholeNumber(0));
    gradCmd
        ->add_option("--edge-epsilon", grad.edgeEpsilon,
                     "ReSTIR: ε of Eq. 27 edge importance sampling, as the fraction of edge samples drawn by length")
        ->check(psdr::cli::finiteNumber(1e-6, 0.999999))
        ->capture_default_str();
    gradCmd->add_flag("--no-edge-guide", grad.noEdgeGuide, "ReSTIR: pick shadow edges by length only (no Eq. 27)");
    gradCmd
        ->add_option("--antithetic", grad.antithetic,
                     "Correlated camera rays mirrored about the pixel centre: 0, 2 or 4")
        ->check(psdr::cli::oneOf({"0", "2", "4"}))
        ->capture_default_str();
    gradCmd->add_flag("--independent-neighbours", grad.independentNeighbours,
                      "ReSTIR: let antithetic paths pick their own neighbours instead of one shared set Q*");
    gradCmd
        ->add_option("--boundary", grad.boundary,
                     "Visibility derivatives: edge (boundary terms by edge sampling) or reparam (Loubet et al. 2019)")
        ->check(psdr::cli::oneOf({"edge", "reparam"}))
        ->capture_default_str();
    gradCmd->add_option("--reparam-rays", grad.reparamRays, "--boundary reparam: auxiliary rays per integral")
        ->check(psdr::cli::wholeNumber(1, 16))
        ->capture_default_str();
    gradCmd
        ->add_option("--reparam-kappa", grad.reparamKappa,
                     "--boundary reparam: concentration of the vMF kernel that convolves large emitter integrals")
        ->check(psdr::cli::positiveNumber())
        ->capture_default_str();
    gradCmd
        ->add_option("--fd", grad.fd, "Central finite differences with step EPS (common random numbers) instead of AD")
        ->check(psdr::cli::positiveNumber());
    gradCmd
        ->add_option(
            "--scale", grad.scale,
            "False-colour PNG: saturate at ±S (fixed, to compare images; default: the 99th percentile of |dI|)")
        ->check(psdr::cli::positiveNumber());
    gradCmd
        ->add_option("--colormap", grad.colormap,
                     "False-colour PNG: auto (one-sided for a derivative of one sign, else diverging) or diverging")
        ->check(psdr::cli::oneOf({"auto", "diverging"}))
        ->capture_default_str();
    gradCmd->add_flag("--context", grad.context,
                      "False-colour PNG: the forward image, dimmed, underneath (one more render)");

    psdr::cli::OptimizeArgs optimize;
    CLI::App* optimizeCmd =
        app.add_subcommand("optimize", "Recover textures, emitter radiance and shapes from target images");
    optimizeCmd->add_option("config", optimize.config, "Optimisation config (.json, see docs/optimize.md)")->required();
    optimizeCmd
        ->add_option("-o,--output", optimize.output,
                     "Output directory (created; loss.csv, snapshots, index.html, checkpoint)")
        ->required();
    optimizeCmd->add_flag("--resume", optimize.resume, "Continue from OUTDIR/checkpoint.cbor");
    optimizeCmd->add_flag(
        "--overwrite", optimize.overwrite,
        "Replace a previous run's outputs in OUTDIR (the cached targets are kept; other files are refused)");
    optimizeCmd->add_option("--threads", optimize.threads, "Worker threads (0 = all cores)")
        ->check(psdr::cli::wholeNumber(0))
        ->capture_default_str();
    addSceneOptions(optimizeCmd, optimize.resolution, optimize.defines);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return psdr::cli::reportParseError(app, e);
    }
    render.given = givenOptions(*renderCmd);
    grad.given = givenOptions(*gradCmd);
    try {
        if (renderCmd->parsed()) return psdr::cli::runRender(render);
        if (gradCmd->parsed()) return psdr::cli::runGrad(grad);
        if (optimizeCmd->parsed()) return psdr::cli::runOptimize(optimize);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "psdr-restir: error: %s\n", e.what());
        return 1;
    } catch (const std::filesystem::filesystem_error& e) {
        // A path the user gave that the system cannot follow (a symbolic link loop, a directory
        // where a file belongs): bad input, not a fault of the program.
        std::fprintf(stderr, "psdr-restir: error: %s: %s\n", e.path1().string().c_str(), e.code().message().c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psdr-restir: internal error: %s\n", e.what());
        return 2;
    }
    return 0;
}
