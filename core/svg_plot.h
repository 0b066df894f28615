// A small SVG line plot with several series and linear or logarithmic axes: the optimizer's loss
// plot, the scaling report and psdr-bench's error-against-time plots.
#pragma once
#include <string>
#include <vector>

namespace psdr {

struct Series {
    std::string label, colour;
    std::vector<double> x, y;  // positive where the axis is logarithmic
    bool dashed = false;
    bool markers = true;  // a dot at every point (off for long curves)
};

struct PlotAxes {
    std::string title, xLabel, yLabel;
    bool logX = true, logY = true;
    bool yFromZero = true;  // a linear y axis starts at 0 (or below); false: fits the data
};

// Text with <, >, & and " escaped for XML and HTML.
std::string xmlEscaped(const std::string& text);

// The SVG starts with a <title> (the plot's title, or "yLabel against xLabel"); labels are escaped.
std::string plotSvg(const PlotAxes& axes, const std::vector<Series>& series);

}  // namespace psdr
