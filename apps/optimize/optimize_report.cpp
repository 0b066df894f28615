#include <psdr/apps/optimize/optimize_report.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <psdr/core/atomic_file.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/core/svg_plot.h>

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

// The names of a parameter's scalars in parameters.csv and in its plot.
std::vector<std::string> componentNames(const Parameter& p) {
    switch (p.kind) {
        case ParameterKind::Albedo:
        case ParameterKind::Radiance:
            return {"r", "g", "b"};
        case ParameterKind::Rotate:
            return {"angle"};
        default:
            return {"x", "y", "z"};
    }
}

const char* quantityName(ParameterKind kind) {
    switch (kind) {
        case ParameterKind::Albedo:
            return "albedo";
        case ParameterKind::Radiance:
            return "radiance";
        case ParameterKind::Translate:
            return "translation";
        case ParameterKind::Rotate:
            return "angle (degrees)";
        case ParameterKind::Scale:
            return "scale factor";
        default:
            return "value";
    }
}

// Parameters whose values are plotted: a few numbers each (meshes and textures are shown by the
// snapshots instead).
bool isPlotted(const DifferentiableScene& scene, const Parameter& p) {
    switch (p.kind) {
        case ParameterKind::Radiance:
        case ParameterKind::Translate:
        case ParameterKind::Rotate:
        case ParameterKind::Scale:
            return true;
        case ParameterKind::Albedo:
            return textureOf(scene, p) == nullptr;
        default:
            return false;
    }
}

// The true values of parameter p (flat like its values), empty when the config gives none. A
// "target_scene" reference of a non-texture parameter is read from the target scene, loaded once
// into `target`; the loop has already checked every reference against the scene.
std::vector<float> referenceOf(const OptimizationLoop& loop, const Parameter& p, std::optional<Scene>& target) {
    const std::vector<ParameterReference>& references = loop.config().references;
    const auto ref = std::find_if(references.begin(), references.end(),
                                  [&](const ParameterReference& r) { return r.name == p.name; });
    if (ref == references.end()) return {};
    if (const Image image = loop.referenceImage(p.name); !image.empty()) {
        std::vector<float> values;
        for (const Color& c : image.pixels()) values.insert(values.end(), {c.x, c.y, c.z});
        return values;
    }
    if (ref->fromTargetScene) {
        if (!target) target = loadScene(loop.config().targetScene);
        return ParameterSet(*target, {p.name}, "").values(*target);
    }
    if (ref->values.size() == 1) return std::vector<float>(p.count, ref->values[0]);
    return ref->values;
}

double rmse(std::span<const float> values, const std::vector<float>& reference) {
    double sum = 0.0;
    for (size_t k = 0; k < reference.size(); ++k) {
        const double d = double(values[k]) - double(reference[k]);
        sum += d * d;
    }
    return std::sqrt(sum / double(std::max<size_t>(reference.size(), 1)));
}

// A path relative to OUTDIR as a URL: parameter names may hold spaces, '#' or '%'.
std::string urlPath(const std::string& path) {
    std::string out;
    for (unsigned char c : path) {
        if (std::isalnum(c) || c == '/' || c == '.' || c == '_' || c == '-') {
            out += char(c);
        } else {
            char escape[4];
            std::snprintf(escape, sizeof(escape), "%%%02X", c);
            out += escape;
        }
    }
    return out;
}

std::string plotFile(const Parameter& p) { return "plots/" + p.name + ".svg"; }
constexpr const char* kErrorPlot = "plots/parameter_error.svg";

// "0.5, 0.25, 1" (at most the first 3 of a block).
std::string valuesText(std::span<const double> values) {
    std::string text;
    for (size_t k = 0; k < values.size(); ++k) text += (k ? ", " : "") + number(values[k], "%.4g");
    return text;
}

const char* kColours[] = {"#d62728", "#2ca02c", "#1f77b4", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

// Splits a CSV row of numbers; false when a field is not a number.
bool parseRow(const std::string& line, std::vector<double>& fields) {
    fields.clear();
    std::istringstream in(line);
    for (std::string field; std::getline(in, field, ',');) {
        char* end = nullptr;
        fields.push_back(std::strtod(field.c_str(), &end));
        if (field.empty() || *end != '\0') return false;
    }
    return true;
}

}  // namespace

OptimizationReport::OptimizationReport(std::filesystem::path outdir, const OptimizationLoop& loop)
    : outdir_(std::move(outdir)), loop_(loop) {
    std::filesystem::create_directories(outdir_ / "snapshots");
    writeTextFile(outdir_ / "config.json", nlohmann::json::parse(loop_.config().json).dump(2) + "\n");
    for (const ParameterConfig& p : loop_.config().parameters)
        if (const Image reference = loop_.referenceImage(p.name); !reference.empty()) {
            std::filesystem::create_directories(outdir_ / "reference");
            writeImage(reference, outdir_ / "reference" / (p.name + ".png"));
        }
    std::optional<Scene> target;
    const std::vector<Parameter>& parameters = loop_.scene().parameters().parameters();
    for (size_t i = 0; i < parameters.size(); ++i)
        tracked_.push_back({i, isPlotted(loop_.scene(), parameters[i]), referenceOf(loop_, parameters[i], target)});
    if (loop_.iteration() > 0) readRows();
    rows_.push_back(currentRow());
    writeParameterFiles();
}

std::string OptimizationReport::parameterHeader() const {
    const std::vector<Parameter>& parameters = loop_.scene().parameters().parameters();
    std::string header = "iteration";
    for (const Tracked& t : tracked_)
        if (t.plotted)
            for (const std::string& c : componentNames(parameters[t.parameter]))
                header += "," + parameters[t.parameter].name + (c == "angle" ? "" : "." + c);
    for (const Tracked& t : tracked_)
        if (!t.reference.empty()) header += "," + parameters[t.parameter].name + ".rmse";
    return header;
}

OptimizationReport::Row OptimizationReport::currentRow() const {
    const std::vector<float> theta = loop_.scene().parameterValues();
    Row row{loop_.iteration(), {}, {}};
    for (const Tracked& t : tracked_) {
        const Parameter& p = loop_.scene().parameters().parameters()[t.parameter];
        const std::span<const float> values(theta.data() + p.base, p.count);
        if (t.plotted) row.values.insert(row.values.end(), values.begin(), values.end());
        if (!t.reference.empty()) row.errors.push_back(rmse(values, t.reference));
    }
    return row;
}

void OptimizationReport::readRows() {
    std::ifstream in(outdir_ / "parameters.csv");
    std::string line;
    if (!std::getline(in, line) || line != parameterHeader()) return;  // none, or of another config
    const Row now = currentRow();
    const size_t values = now.values.size();
    std::vector<double> fields;
    while (std::getline(in, line) && parseRow(line, fields) && fields.size() == 1 + values + now.errors.size()) {
        const int iteration = int(fields[0]);
        if (iteration >= loop_.iteration()) break;  // after the checkpoint: computed again
        rows_.push_back({iteration, std::vector<double>(fields.begin() + 1, fields.begin() + 1 + long(values)),
                         std::vector<double>(fields.begin() + 1 + long(values), fields.end())});
    }
}

void OptimizationReport::writeParameterFiles() const {
    const std::string header = parameterHeader();
    if (header == "iteration") return;  // only textures without references: nothing to tabulate
    std::ostringstream csv;
    csv << header << '\n';
    for (const Row& r : rows_) {
        csv << r.iteration;
        for (double v : r.values) csv << ',' << number(v, "%.9g");
        for (double e : r.errors) csv << ',' << number(e, "%.9g");
        csv << '\n';
    }
    writeTextFile(outdir_ / "parameters.csv", csv.str());
}

void OptimizationReport::writePlots() const {
    const std::vector<Parameter>& parameters = loop_.scene().parameters().parameters();
    std::filesystem::create_directories(outdir_ / "plots");
    const bool markers = rows_.size() <= 40;
    size_t column = 0, errorColumn = 0;
    std::vector<Series> errors;
    for (const Tracked& t : tracked_) {
        const Parameter& p = parameters[t.parameter];
        if (!t.reference.empty()) {
            Series e{p.name, kColours[errors.size() % std::size(kColours)], {}, {}, false, markers};
            for (const Row& r : rows_)
                if (const double v = r.errors[errorColumn]; v > 0.0 && std::isfinite(v))
                    e.x.push_back(r.iteration), e.y.push_back(v);
            errors.push_back(e);
            ++errorColumn;
        }
        if (!t.plotted) continue;
        const std::vector<std::string> names = componentNames(p);
        std::vector<Series> series;
        for (size_t c = 0; c < names.size(); ++c, ++column) {
            Series s{names[c], names.size() == 1 ? "#1f5fbf" : kColours[c], {}, {}, false, markers};
            for (const Row& r : rows_)
                if (std::isfinite(r.values[column])) s.x.push_back(r.iteration), s.y.push_back(r.values[column]);
            series.push_back(s);
        }
        // The true values, dashed, across the same iterations.
        for (size_t c = 0; c < t.reference.size() && !rows_.empty(); ++c)
            series.push_back({names[c] + " (true)",
                              series[c].colour,
                              {double(rows_.front().iteration), double(rows_.back().iteration)},
                              {double(t.reference[c]), double(t.reference[c])},
                              true,
                              false});
        PlotAxes axes{p.name + " over the iterations", "iteration", quantityName(p.kind), false, false};
        axes.yFromZero = false;
        writeTextFile(outdir_ / plotFile(p), plotSvg(axes, series));
    }
    if (!errors.empty())
        writeTextFile(outdir_ / kErrorPlot, plotSvg({"error of each parameter (RMSE against its true value)",
                                                     "iteration", "RMSE", false, true},
                                                    errors));
}

void OptimizationReport::writeLossFiles() {
    const bool withError = !loop_.config().references.empty(), withShape = loop_.hasVertexParameters();
    std::ostringstream csv;
    csv << "iteration,loss,seconds" << (withError ? ",param_error" : "")
        << (withShape ? ",regularization,flipped,degenerate" : "") << '\n';
    for (const IterationRecord& r : loop_.history()) {
        csv << r.iteration << ',' << number(r.loss, "%.9g") << ',' << number(r.seconds, "%.6f");
        if (withError) csv << ',' << number(r.paramError.value_or(NAN), "%.9g");
        if (withShape)
            csv << ',' << number(r.regularization, "%.9g") << ',' << r.triangles.flipped << ','
                << r.triangles.degenerate;
        csv << '\n';
    }
    writeTextFile(outdir_ / "loss.csv", csv.str());
    writeTextFile(outdir_ / "loss.svg", lossPlotSvg(loop_.history()));
    if (rows_.back().iteration == loop_.iteration()) rows_.pop_back();
    rows_.push_back(currentRow());
    writeParameterFiles();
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
                              {"width", texture->width()},
                              {"height", texture->height()}};
        } else {
            params[p.name] = std::vector<float>(theta.begin() + p.base, theta.begin() + p.base + p.count);
        }
    }
    writeTextFile(outdir_ / "params.json",
                  nlohmann::json{{"iteration", loop_.iteration()}, {"parameters", params}}.dump(2) + "\n");
    latest_ = "snapshots/" + std::string(name);
    writePlots();
    writeIndex(!loop_.finished());
}

void OptimizationReport::writeIndex(bool running) const {
    const OptimizationConfig& config = loop_.config();
    const std::vector<Parameter>& parameters = loop_.scene().parameters().parameters();
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>psdr-restir optimize</title>\n";
    if (running) html << "<meta http-equiv=\"refresh\" content=\"5\">\n";
    html << "<style>body{font-family:sans-serif;margin:1.5em}img.px{image-rendering:pixelated}"
            "td,th{padding:0 1em 0.5em "
            "0;vertical-align:top;text-align:left}pre{background:#f4f4f4;padding:1em;white-space:pre-wrap}"
            ".plots img{margin:0 1em 1em 0}</style></head><body>\n";
    html << "<h1>psdr-restir optimize</h1>\n<p>" << xmlEscaped(config.file.string()) << ": iteration "
         << loop_.iteration() << " of " << config.iterations << (running ? " (running)" : "") << ", method "
         << methodName(config.render.method) << ", "
         << number(loop_.history().empty() ? 0.0 : loop_.history().back().seconds, "%.2f") << " s";
    if (!loop_.history().empty()) html << ", last loss " << number(loop_.history().back().loss);
    if (const auto error = loop_.parameterError()) html << ", parameter RMSE " << number(*error);
    if (loop_.skippedGradients() > 0)
        html << ", " << loop_.skippedGradients() << " non-finite gradient entries skipped";
    html << ". Data: <a href=\"loss.csv\">loss.csv</a>, <a href=\"params.json\">params.json</a>";
    if (std::filesystem::exists(outdir_ / "parameters.csv")) html << ", <a href=\"parameters.csv\">parameters.csv</a>";
    html << ".</p>\n<img src=\"loss.svg\" alt=\"loss plot\">\n";

    // Every parameter: its values at the first row and now, the truth, and its error.
    html << "<h2>Parameters</h2>\n<table><tr><th>parameter</th><th>first recorded</th><th>now</th><th>true</th>"
            "<th>RMSE first → now</th></tr>\n";
    size_t column = 0, errorColumn = 0;
    for (const Tracked& t : tracked_) {
        const Parameter& p = parameters[t.parameter];
        const Row &first = rows_.front(), &now = rows_.back();
        html << "<tr><td>" << xmlEscaped(p.name) << "</td>";
        if (t.plotted) {
            const size_t n = p.count;
            html << "<td>" << valuesText(std::span(first.values).subspan(column, n)) << " (iteration "
                 << first.iteration << ")</td><td>" << valuesText(std::span(now.values).subspan(column, n))
                 << "</td><td>";
            if (!t.reference.empty()) html << valuesText(std::vector<double>(t.reference.begin(), t.reference.end()));
            html << "</td>";
            column += n;
        } else {
            const Image* texture = textureOf(loop_.scene(), p);
            const std::string what =
                texture ? "texture " + std::to_string(texture->width()) + "×" + std::to_string(texture->height())
                        : std::to_string(p.count / (p.kind == ParameterKind::Vertices ? 3 : 1)) +
                              (p.kind == ParameterKind::Vertices ? " vertices" : " heights");
            html << "<td colspan=\"2\">" << what << " (see the snapshots)</td><td>"
                 << (t.reference.empty() ? "" : "known") << "</td>";
        }
        if (t.reference.empty()) {
            html << "<td>no reference</td></tr>\n";
            continue;
        }
        html << "<td>" << number(first.errors[errorColumn], "%.4g") << " → " << number(now.errors[errorColumn], "%.4g")
             << "</td></tr>\n";
        ++errorColumn;
    }
    html << "</table>\n<div class=\"plots\">";
    if (!latest_.empty()) {
        if (errorColumn > 0) html << "<img src=\"" << kErrorPlot << "\" alt=\"error of each parameter\">";
        for (const Tracked& t : tracked_)
            if (t.plotted)
                html << "<img src=\"" << urlPath(plotFile(parameters[t.parameter])) << "\" alt=\""
                     << xmlEscaped(parameters[t.parameter].name) << " over the iterations\">";
    }
    html << "</div>\n";

    std::vector<std::string> snapshots;  // those that hold all their files, for the slider
    if (!latest_.empty()) {
        std::vector<std::string> files;
        for (size_t v = 0; v < loop_.viewCount(); ++v) files.push_back("view" + std::to_string(v) + ".png");
        for (const Parameter& p : parameters)
            if (textureOf(loop_.scene(), p)) files.push_back(p.name + ".png");
        for (const auto& entry : std::filesystem::directory_iterator(outdir_ / "snapshots")) {
            const std::string name = entry.path().filename().string();
            const bool complete = std::all_of(files.begin(), files.end(), [&](const std::string& f) {
                return std::filesystem::is_regular_file(entry.path() / f);
            });
            if (entry.is_directory() && name.size() == 6 && std::all_of(name.begin(), name.end(), ::isdigit) &&
                complete)
                snapshots.push_back(name);
        }
        std::sort(snapshots.begin(), snapshots.end());
    }
    if (!snapshots.empty()) {
        const std::string shown = "snapshots/" + snapshots.back();
        const int width = loop_.target(0).width();
        const int zoom = std::clamp(960 / (3 * width + 4), 1, 12);
        html << "<h2>Snapshots: rendered | target | |difference|</h2>\n"
             << "<p><label>snapshot <input type=\"range\" id=\"snapshot\" min=\"0\" max=\"" << snapshots.size() - 1
             << "\" value=\"" << snapshots.size() - 1 << "\"></label> <span id=\"snapshot-label\">" << shown
             << "</span> &nbsp; <label>zoom <input type=\"range\" id=\"zoom\" min=\"1\" max=\"12\" value=\"" << zoom
             << "\"></label></p>\n<table><tr>";
        for (size_t v = 0; v < loop_.viewCount(); ++v) {
            const int w = 3 * loop_.target(v).width() + 4;
            html << "<td>view " << v << "<br><img class=\"px\" data-file=\"view" << v << ".png\" data-width=\"" << w
                 << "\" width=\"" << zoom * w << "\" src=\"" << shown << "/view" << v << ".png\" alt=\"view " << v
                 << "\"></td>";
            if (v % 2 == 1 && v + 1 < loop_.viewCount()) html << "</tr><tr>";
        }
        html << "</tr></table>\n<table><tr>";
        for (const Parameter& p : parameters) {
            if (!textureOf(loop_.scene(), p)) continue;
            const std::string file = urlPath(p.name + ".png");
            html << "<td>" << xmlEscaped(p.name) << "<br><img class=\"px\" width=\"256\" data-file=\"" << file
                 << "\" src=\"" << shown << "/" << file << "\" alt=\"" << xmlEscaped(p.name) << "\"></td>";
            if (!loop_.referenceImage(p.name).empty())
                html << "<td>true<br><img class=\"px\" width=\"256\" src=\"reference/" << file << "\" alt=\"true "
                     << xmlEscaped(p.name) << "\"></td>";
        }
        html << "</tr></table>\n";
        // The slider swaps every data-file image to the chosen snapshot; the zoom scales the views.
        // Both are kept in the URL's fragment, so the automatic reload of a running report keeps them.
        html << "<script>\n(function () {\n  const snapshots = [";
        for (size_t i = 0; i < snapshots.size(); ++i) html << (i ? ", " : "") << '"' << snapshots[i] << '"';
        html << "];\n"
                "  const slider = document.getElementById('snapshot'), zoom = document.getElementById('zoom');\n"
                "  const label = document.getElementById('snapshot-label');\n"
                "  const state = new URLSearchParams(location.hash.slice(1));\n"
                "  if (state.has('snapshot') && state.get('snapshot') !== 'latest') slider.value = "
                "state.get('snapshot');\n"
                "  if (state.has('zoom')) zoom.value = state.get('zoom');\n"
                "  function show() {\n"
                "    const i = Number(slider.value), dir = 'snapshots/' + snapshots[i];\n"
                "    label.textContent = 'iteration ' + Number(snapshots[i]) + ' (' + (i + 1) + ' of ' + "
                "snapshots.length + ')';\n"
                "    for (const img of document.querySelectorAll('img[data-file]')) img.src = dir + '/' + "
                "img.dataset.file;\n"
                "    for (const img of document.querySelectorAll('img[data-width]'))\n"
                "      img.width = Number(img.dataset.width) * Number(zoom.value);\n"
                "    const at = i === snapshots.length - 1 ? 'latest' : String(i);\n"
                "    location.replace('#snapshot=' + at + '&zoom=' + zoom.value);\n"
                "  }\n"
                "  slider.addEventListener('input', show);\n"
                "  zoom.addEventListener('input', show);\n"
                "  show();\n"
                "})();\n</script>\n";
    }
    html << "<h2>Config</h2>\n<pre>" << xmlEscaped(nlohmann::json::parse(config.json).dump(2))
         << "</pre>\n</body></html>\n";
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
