// psdr-restir grad: the derivative image dI/dθ of one scalar parameter, by the gradient pipeline
// (interior, primary, pixel and secondary boundary terms) or, with --fd EPS, by central
// finite differences of two renders with common random numbers. The false-colour picture (with its
// colour bar) is written next to the EXR, or is the output itself for -o d.png.
#include <cstdio>
#include <filesystem>

#include <psdr/apps/cli_support.h>
#include <psdr/core/colormap.h>
#include <psdr/core/error.h>
#include <psdr/core/parallel.h>
#include <psdr/core/progress.h>
#include <psdr/core/resources.h>
#include <psdr/core/suggest.h>
#include <psdr/integrators/pipeline/central_difference.h>
#include <psdr/integrators/pipeline/frame_sequence.h>

namespace psdr::cli {
namespace {

std::vector<std::string> splitTerms(const std::string& terms) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= terms.size()) {
        const size_t comma = terms.find(',', start);
        out.push_back(terms.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

// --terms: "default" is what the parameters need (docs/derivations.md §4).
GradientTerms parseTerms(const GradArgs& args, const ParameterSet& parameters) {
    if (args.terms == "default") return neededGradientTerms(parameters);
    GradientTerms terms;
    for (const std::string& term : splitTerms(args.terms))
        if (!selectGradientTerm(terms, term))
            fail("", "--terms", "unknown term '" + term + "' (interior, primary, pixel, secondary, all)");
    return terms;
}

std::string termNames(const GradientTerms& terms) {
    std::vector<std::string> names;
    if (terms.interior) names.push_back("interior");
    if (terms.primary) names.push_back("primary");
    if (terms.pixel) names.push_back("pixel");
    if (terms.secondary) names.push_back("secondary");
    return nameList(names);
}

// --terms that the estimate does not use (--fd) or that are all zero for the parameter.
void warnAboutTerms(const GradArgs& args, const GradientTerms& terms, const ParameterSet& parameters) {
    if (args.terms == "default") return;
    if (args.fd > 0.0) {
        warnIdle("--terms", "does nothing with --fd (central differences include every term)");
        return;
    }
    // With --boundary reparam the interior estimator carries the visibility derivatives too.
    const GradientTerms needed =
        args.boundary == "reparam" ? GradientTerms{.interior = true} : neededGradientTerms(parameters);
    const bool zero = !((terms.interior && needed.interior) || (terms.primary && needed.primary) ||
                        (terms.pixel && needed.pixel) || (terms.secondary && needed.secondary));
    if (zero)
        warnIdle("--terms", termNames(terms) + ": none of these terms depends on " + parameterBlockOf(args.param) +
                                " (it needs " + termNames(needed) + "): the derivative image is zero");
}

// An 8-bit output (.png, .jpg) of a derivative holds its false-colour picture, so that negative
// values are not clamped away; an EXR holds the signed values and gets the picture beside it.
bool isPicture(const std::string& output) { return std::filesystem::path(output).extension() != ".exr"; }

std::filesystem::path picturePathBeside(const std::string& output) {
    std::filesystem::path png = output;
    return png.replace_extension(".png");
}

// The range and the colour map of a derivative's picture: --scale or the robust scale of the
// image, one-sided for an image of one sign unless --colormap diverging.
struct PictureScale {
    float scale;
    ColourMap map;
};
PictureScale pictureScale(const GradArgs& args, const Image& derivative) {
    return {args.scale > 0.0 ? float(args.scale) : robustSignedScale(derivative),
            args.colormap == "diverging" ? ColourMap::Diverging : chooseColourMap(derivative)};
}

// "blue -0.1 … white 0 … red +0.1", what the picture's colours mean.
std::string describe(const PictureScale& p) {
    const std::string s = colourBarLabel(p.scale), minus = colourBarLabel(-p.scale);
    switch (p.map) {
        case ColourMap::Positive:
            return "one-sided: white 0 … dark red " + s;
        case ColourMap::Negative:
            return "one-sided: dark blue " + minus + " … white 0";
        default:
            return "diverging: blue " + minus + " … white 0 … red " + s;
    }
}

}  // namespace

int runGrad(const GradArgs& args) {
    if (isPicture(args.output)) checkOutputs(args);
    else
        checkOutputs(args, {{"the false-colour PNG beside -o", picturePathBeside(args.output).string()}});
    GradientOptions options(renderOptions(args));  // the passes sample like a render
    options.primarySamples = args.primarySamples;
    options.antithetic = args.antithetic;
    options.restir.shareAntitheticNeighbours = !args.independentNeighbours;
    options.pixelSamples = args.pixelSamples;
    options.secondarySamples = args.secondarySamples;
    options.edgeGuide = EdgeGuideOptions{!args.noEdgeGuide, float(args.edgeEpsilon)};
    options.visibility = args.boundary == "reparam" ? VisibilityMethod::Reparam : VisibilityMethod::Edge;
    options.reparam.auxiliaryRays = args.reparamRays;
    options.reparam.kappa = args.reparamKappa;
    SequenceOptions sequence = sequenceOptions(args);
    if (args.fd > 0.0 && (args.frames > 1 || args.burnIn > 0 || !args.animate.empty()))
        fail("", "--fd", "finite differences are of a single frame (drop --frames, --burn-in, --animate)");
    const ThreadLimit threads(args.threads);

    Timer loadTimer;
    const auto loaded = loadDifferentiableScene(args, {parameterBlockOf(args.param)});
    DifferentiableScene& scene = *loaded;
    const ad::ParamIndex k = scene.parameters().scalarIndex(args.param);
    options.terms = parseTerms(args, scene.parameters());
    const double secondsLoad = loadTimer.seconds();
    warnAboutIdleOptions(args);
    warnAboutTerms(args, *options.terms, scene.parameters());

    // Central differences render twice; a derivative frame has one sampled pass.
    ProgressLog progress("grad", size_t(args.burnIn + args.frames), "frame", args.fd > 0.0 ? 2 : 1);
    sequence.onFrame = [&] { progress.unitDone(); };
    SequenceResult frames;
    if (args.fd > 0.0) {
        const RenderResult d = centralDifference(scene, k, options, args.fd);
        frames.last = frames.mean = d.image;
        frames.rays = d.rays;
        frames.nonFinite = d.nonFinite;
        frames.seconds = d.seconds;
        frames.frames = 1;
    } else {
        frames = derivativeSequence(scene, k, options, sequence);
    }

    // The forward image of the last frame's state, for --context.
    const Image context = args.context ? renderSequence(scene, renderOptions(args), SequenceOptions{}).last : Image();
    const Image* under = args.context ? &context : nullptr;
    const auto write = [&](const Image& derivative, const std::string& path) {
        if (!isPicture(path)) {
            writeImage(derivative, path);
            return;
        }
        const PictureScale p = pictureScale(args, derivative);
        writeImage(derivativePicture(derivative, p.scale, p.map, under), path);
    };
    write(frames.last, args.output);
    if (!args.meanOut.empty()) write(frames.mean, args.meanOut);
    const PictureScale picture = pictureScale(args, frames.last);
    std::string wrote = args.output;
    if (!isPicture(args.output)) {
        const std::filesystem::path png = picturePathBeside(args.output);
        writeImage(derivativePicture(frames.last, picture.scale, picture.map, under), png);
        wrote += " and " + png.string();
    }
    std::fprintf(stderr, "psdr-restir: wrote %s (false colour, %s)\n", wrote.c_str(), describe(picture).c_str());
    writeStats(args, secondsLoad, frames,
               {{"param", args.param},
                {"estimator", args.fd > 0.0 ? "finite_differences" : "pipeline"},
                {"fd_step", args.fd},
                {"png_scale", picture.scale},
                {"png_colormap", colourMapName(picture.map)}});
    return 0;
}

}  // namespace psdr::cli
