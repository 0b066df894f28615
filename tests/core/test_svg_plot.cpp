// core/svg_plot.h: the line plot behind loss.svg, the scaling report and psdr-bench's plots.
#include <gtest/gtest.h>

#include <string>

#include <psdr/core/svg_plot.h>

namespace psdr {
namespace {

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// The plot box runs from x = 70 to 450 and from y = 34 to 314 (core/svg_plot.cpp's margins).
TEST(SvgPlot, SeriesSpanTheBoxOnLogAxesWithDecadeTicks) {
    const Series a{"a", "#000", {1.0, 10.0, 100.0}, {0.01, 0.1, 1.0}};
    const std::string svg = plotSvg({"title", "x", "y", true, true}, {a});
    EXPECT_EQ(count(svg, "<polyline"), 1);
    EXPECT_EQ(count(svg, "<circle"), 3);
    // Whole decades around the data: the first point sits at the box's lower left, the last at its
    // upper right, the middle one halfway on both axes.
    EXPECT_NE(svg.find("points=\"70,314 260,174 450,34 \""), std::string::npos) << svg;
    for (const char* tick : {">0.01</text>", ">0.1</text>", ">1</text>", ">10</text>", ">100</text>"})
        EXPECT_NE(svg.find(tick), std::string::npos) << tick;
}

TEST(SvgPlot, LinearAxisStartsAtZeroAndMarkersAreOptional) {
    Series a{"a", "#000", {0.0, 5.0, 10.0}, {1.0, 2.0, 3.0}}, b = a;
    b.label = "b", b.dashed = true, b.markers = false;
    const std::string svg = plotSvg({"", "x", "y", false, true}, {a, b});
    EXPECT_EQ(count(svg, "<polyline"), 2);
    EXPECT_EQ(count(svg, "<circle"), 3);                     // a's only
    EXPECT_EQ(count(svg, "stroke-dasharray"), 2);            // b's curve and its legend line
    EXPECT_NE(svg.find("points=\"70,"), std::string::npos);  // x = 0 at the left edge
}

// Every plot carries a <title> (shown as a tooltip and read by screen readers), labels are
// escaped, and a linear axis can fit the data instead of starting at 0.
TEST(SvgPlot, TitlesEscapingAndAFittedAxis) {
    const Series a{"a<b", "#000", {0.0, 1.0}, {10.0, 11.0}};
    EXPECT_NE(plotSvg({"x & y", "iteration", "value", false, false}, {a}).find("<title>x &amp; y</title>"),
              std::string::npos);
    const std::string untitled = plotSvg({"", "iteration", "value", false, false}, {a});
    EXPECT_NE(untitled.find("<title>value against iteration</title>"), std::string::npos) << untitled;
    EXPECT_NE(untitled.find(">a&lt;b</text>"), std::string::npos);
    PlotAxes fitted{"", "iteration", "value", false, false};
    fitted.yFromZero = false;
    const std::string svg = plotSvg(fitted, {a});
    // y from 9.95 to 11.05 (a 5% margin): 10 and 11 lie 0.05/1.1 of the box's 280 px inside it.
    EXPECT_NE(svg.find("points=\"70,301.273 431.905,46.7273 \""), std::string::npos) << svg;
    EXPECT_NE(svg.find(">10.5</text>"), std::string::npos);
}

}  // namespace
}  // namespace psdr
