// A small SVG line plot with several series and linear or logarithmic axes, for the scaling
// report and psdr-bench's error-against-time plots. (apps/optimize_report's lossPlotSvg draws only loss against iteration.)
#pragma once
#include <string>
#include <vector>

namespace psdr::bench {

struct Series {
    std::string label, colour;
    std::vector<double> x, y;  // positive where the axis is logarithmic
    bool dashed = false;
};

struct PlotAxes {
    std::string title, xLabel, yLabel;
    bool logX = true, logY = true;
};

std::string plotSvg(const PlotAxes& axes, const std::vector<Series>& series);

}  // namespace psdr::bench
