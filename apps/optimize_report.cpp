#include "apps/optimize_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include "core/atomic_file.h"
#include "core/svg_plot.h"

namespace psdr::cli {
namespace {

std::string number(double v, const char* format = "%.6g") {
    char text[64];
    std::snprintf(text, sizeof(text), format, v);
    return text;
}

// rendered | target | |rendered − target|, separated by white bars.
Image sideBySide(const Image& rendered, const Image& target) {
    constexpr int gap = 2;
    const int w = rendered.width(), h = rendered.height();
    Image out(3 * w + 2 * gap, h, Color(1.0f));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            out(x, y) = rendered(x, y);
            out(w + gap + x, y) = target(x, y);
            out(2 * (w + gap) + x, y) = glm::abs(rendered(x, y) - target(x, y));
        }
    return out;
}

// The texture behind an albedo parameter, or null for a constant.
const Image* textureOf(const DifferentiableScene& scene, const Parameter& p) {
    if (p.kind != ParameterKind::Albedo) return nullptr;
    const Texture& albedo = scene.scene().materials[size_t(p.target)].albedo;
    return albedo.isConstant() ? nullptr : albedo.image().get();
}

}  // namespace

OptimizationReport::OptimizationReport(std::filesystem::path outdir, const OptimizationLoop& loop)
    : outdir_(std::move(outdir)), loop_(loop) {
    std::filesystem::create_directories(outdir_ / "snapshots");
    writeTextFile(outdir_ / "config.json", loop_.config().json.dump(2) + "\n");
    for (const ParameterConfig& p : loop_.config().parameters)
        if (const Image reference = loop_.referenceImage(p.name); !reference.empty()) {
            std::filesystem::create_directories(outdir_ / "reference");
            writeImage(reference, outdir_ / "reference" / (p.name + ".png"));
        }
}

void OptimizationReport::writeLossFiles() const {
    const bool withError = !loop_.config().references.empty(), withShape = loop_.hasVertexParameters();
    std::ostringstream csv;
    csv << "iteration,loss,seconds" << (withError ? ",param_error" : "") << (withShape ? ",regularization,flipped,degenerate" : "")
        << '\n';
    for (const IterationRecord& r : loop_.history()) {
        csv << r.iteration << ',' << number(r.loss, "%.9g") << ',' << number(r.seconds, "%.6f");
        if (withError) csv << ',' << number(r.paramError.value_or(NAN), "%.9g");
        if (withShape) csv << ',' << number(r.regularization, "%.9g") << ',' << r.triangles.flipped << ',' << r.triangles.degenerate;
        csv << '\n';
    }
    writeTextFile(outdir_ / "loss.csv", csv.str());
    writeTextFile(outdir_ / "loss.svg", lossPlotSvg(loop_.history()));
}

void OptimizationReport::snapshot() {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d", loop_.iteration());
    const std::filesystem::path dir = outdir_ / "snapshots" / name;
    std::filesystem::create_directories(dir);
    for (size_t v = 0; v < loop_.viewCount(); ++v)
        writeImage(sideBySide(loop_.renderView(v), loop_.target(v)), dir / ("view" + std::to_string(v) + ".png"));

    const DifferentiableScene& scene = loop_.scene();
    const std::vector<float> theta = scene.parameterValues();
    nlohmann::json params = nlohmann::json::object();
    for (const Parameter& p : scene.parameters().parameters()) {
        if (const Image* texture = textureOf(scene, p)) {
            writeImage(*texture, dir / (p.name + ".png"));
            writeImage(*texture, dir / (p.name + ".exr"));
            params[p.name] = {{"texture", "snapshots/" + std::string(name) + "/" + p.name + ".exr"},
                              {"width", texture->width()}, {"height", texture->height()}};
        } else {
            params[p.name] = std::vector<float>(theta.begin() + p.base, theta.begin() + p.base + p.count);
        }
    }
    writeTextFile(outdir_ / "params.json", nlohmann::json{{"iteration", loop_.iteration()}, {"parameters", params}}.dump(2) + "\n");
    latest_ = "snapshots/" + std::string(name);
    writeIndex(!loop_.finished());
}

void OptimizationReport::writeIndex(bool running) const {
    const OptimizationConfig& config = loop_.config();
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>psdr-restir optimize</title>\n";
    if (running) html << "<meta http-equiv=\"refresh\" content=\"5\">\n";
    html << "<style>body{font-family:sans-serif;margin:1.5em}img.px{image-rendering:pixelated}"
            "td{padding:0 1em 1em 0;vertical-align:top}pre{background:#f4f4f4;padding:1em}</style></head><body>\n";
    html << "<h1>psdr-restir optimize</h1>\n<p>" << xmlEscaped(config.file.string()) << ": iteration " << loop_.iteration()
         << " of " << config.iterations << (running ? " (running)" : "") << ", method " << methodName(config.render.method)
         << ", " << number(loop_.history().empty() ? 0.0 : loop_.history().back().seconds, "%.2f") << " s";
    if (!loop_.history().empty()) html << ", last loss " << number(loop_.history().back().loss);
    if (const auto error = loop_.parameterError()) html << ", parameter RMSE " << number(*error);
    if (loop_.skippedGradients() > 0) html << ", " << loop_.skippedGradients() << " non-finite gradient entries skipped";
    html << ". Data: <a href=\"loss.csv\">loss.csv</a>, <a href=\"params.json\">params.json</a>.</p>\n";
    html << "<img src=\"loss.svg\" alt=\"loss plot\">\n";
    if (!latest_.empty()) {
        html << "<h2>Views (" << latest_ << "): rendered | target | |difference|</h2>\n<table><tr>";
        for (size_t v = 0; v < loop_.viewCount(); ++v)
            html << "<td>view " << v << "<br><img class=\"px\" width=\"" << 3 * 2 * loop_.target(v).width() << "\" src=\""
                 << latest_ << "/view" << v << ".png\"></td>";
        html << "</tr></table>\n<h2>Parameters</h2>\n<table><tr>";
        for (const Parameter& p : loop_.scene().parameters().parameters()) {
            if (!textureOf(loop_.scene(), p)) continue;
            html << "<td>" << xmlEscaped(p.name) << "<br><img class=\"px\" width=\"256\" src=\"" << latest_ << "/" << p.name << ".png\"></td>";
            if (!loop_.referenceImage(p.name).empty())
                html << "<td>reference<br><img class=\"px\" width=\"256\" src=\"reference/" << p.name << ".png\"></td>";
        }
        html << "</tr></table>\n";
    }
    html << "<h2>Config</h2>\n<pre>" << xmlEscaped(config.json.dump(2)) << "</pre>\n</body></html>\n";
    writeTextFile(outdir_ / "index.html", html.str());
}

std::string lossPlotSvg(const std::vector<IterationRecord>& history) {
    // Loss and parameter RMSE against iteration, each where it is positive (logarithmic axis).
    Series loss{"loss", "#1f5fbf", {}, {}, false, false}, error{"parameter RMSE", "#d9730d", {}, {}, false, false};
    for (const IterationRecord& r : history) {
        if (r.loss > 0.0 && std::isfinite(r.loss)) loss.x.push_back(r.iteration), loss.y.push_back(r.loss);
        if (r.paramError && *r.paramError > 0.0) error.x.push_back(r.iteration), error.y.push_back(*r.paramError);
    }
    return plotSvg({"", "iteration", "loss, parameter RMSE", false, true}, {loss, error});
}

}  // namespace psdr::cli
