#include <psdr/core/svg_plot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace psdr {
namespace {

constexpr double kWidth = 600, kHeight = 360, kLeft = 70, kRight = 150, kTop = 34, kBottom = 46;

// One axis: data value → [0, 1] along it, with its tick values.
struct Axis {
    bool log;
    double lo, hi;  // in axis units (log10 of the value when logarithmic)

    double unit(double v) const { return ((log ? std::log10(v) : v) - lo) / (hi - lo); }
    std::vector<double> ticks() const {
        std::vector<double> t;
        if (log) {
            for (double d = lo; d <= hi + 1e-9; d += 1.0) t.push_back(std::pow(10.0, d));
            return t;
        }
        const double step = niceStep((hi - lo) / 5.0);
        for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
            t.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);  // never "-0" or "1e-17" for zero
        return t;
    }
    static double niceStep(double rough) {
        const double decade = std::pow(10.0, std::floor(std::log10(rough)));
        for (double m : {1.0, 2.0, 5.0})
            if (m * decade >= rough) return m * decade;
        return 10.0 * decade;
    }
};

// Whole decades around the data on a log axis; from 0 (or the minimum, if negative) on a linear one,
// or the data's range with a margin when `fromZero` is false.
Axis axisFor(bool log, const std::vector<double>& values, bool fromZero = true) {
    double lo = 1e300, hi = -1e300;
    for (double v : values) {
        const double a = log ? std::log10(v) : v;
        lo = std::min(lo, a), hi = std::max(hi, a);
    }
    if (values.empty()) lo = 0.0, hi = 1.0;
    if (log) return {true, std::floor(lo), std::max(std::ceil(hi), std::floor(lo) + 1.0)};
    if (!fromZero) {
        const double margin = hi > lo ? 0.05 * (hi - lo) : std::max(0.05 * std::abs(hi), 1e-6);
        return {false, lo - margin, hi + margin};
    }
    lo = std::min(lo, 0.0);
    return {false, lo, hi > lo ? hi * 1.05 : lo + 1.0};
}

std::string tickLabel(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", v);
    return text;
}

}  // namespace

std::string xmlEscaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '&':
                out += "&amp;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string plotSvg(const PlotAxes& axes, const std::vector<Series>& series) {
    std::vector<double> xs, ys;
    for (const Series& s : series)
        xs.insert(xs.end(), s.x.begin(), s.x.end()), ys.insert(ys.end(), s.y.begin(), s.y.end());
    const Axis ax = axisFor(axes.logX, xs), ay = axisFor(axes.logY, ys, axes.yFromZero);
    const double plotRight = kWidth - kRight, plotBottom = kHeight - kBottom;
    const auto px = [&](double v) { return kLeft + (plotRight - kLeft) * ax.unit(v); };
    const auto py = [&](double v) { return plotBottom - (plotBottom - kTop) * ay.unit(v); };

    std::ostringstream svg;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
        << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    svg << "<title>" << xmlEscaped(axes.title.empty() ? axes.yLabel + " against " + axes.xLabel : axes.title)
        << "</title>\n";
    svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    svg << "<text x=\"" << (kLeft + plotRight) / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">"
        << xmlEscaped(axes.title) << "</text>\n";
    for (double t : ax.ticks())
        svg << "<line x1=\"" << px(t) << "\" y1=\"" << kTop << "\" x2=\"" << px(t) << "\" y2=\"" << plotBottom
            << "\" stroke=\"#ddd\"/><text x=\"" << px(t) << "\" y=\"" << plotBottom + 16 << "\" text-anchor=\"middle\">"
            << tickLabel(t) << "</text>\n";
    for (double t : ay.ticks())
        svg << "<line x1=\"" << kLeft << "\" y1=\"" << py(t) << "\" x2=\"" << plotRight << "\" y2=\"" << py(t)
            << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 6 << "\" y=\"" << py(t) + 4 << "\" text-anchor=\"end\">"
            << tickLabel(t) << "</text>\n";
    svg << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << plotRight - kLeft << "\" height=\""
        << plotBottom - kTop << "\" fill=\"none\" stroke=\"black\"/>\n";
    svg << "<text x=\"" << (kLeft + plotRight) / 2 << "\" y=\"" << kHeight - 8 << "\" text-anchor=\"middle\">"
        << xmlEscaped(axes.xLabel) << "</text>\n";
    const double midY = (kTop + plotBottom) / 2;
    svg << "<text x=\"18\" y=\"" << midY << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << midY << ")\">"
        << xmlEscaped(axes.yLabel) << "</text>\n";
    for (size_t i = 0; i < series.size(); ++i) {
        const Series& s = series[i];
        const std::string dash = s.dashed ? "\" stroke-dasharray=\"5,3" : "";
        svg << "<polyline fill=\"none\" stroke=\"" << s.colour << dash << "\" stroke-width=\"1.5\" points=\"";
        for (size_t k = 0; k < s.x.size(); ++k) svg << px(s.x[k]) << "," << py(s.y[k]) << " ";
        svg << "\"/>\n";
        for (size_t k = 0; s.markers && k < s.x.size(); ++k)
            svg << "<circle cx=\"" << px(s.x[k]) << "\" cy=\"" << py(s.y[k]) << "\" r=\"3\" fill=\"" << s.colour
                << "\"/>\n";
        const double legendY = kTop + 14 + 18 * double(i);
        svg << "<line x1=\"" << plotRight + 10 << "\" y1=\"" << legendY - 4 << "\" x2=\"" << plotRight + 30
            << "\" y2=\"" << legendY - 4 << "\" stroke=\"" << s.colour << dash << "\" stroke-width=\"2\"/><text x=\""
            << plotRight + 36 << "\" y=\"" << legendY << "\">" << xmlEscaped(s.label) << "</text>\n";
    }
    svg << "</svg>\n";
    return svg.str();
}

}  // namespace psdr
