// core/svg_plot.h: the line plot behind loss.svg, the scaling report and psdr-bench's plots.
#include <gtest/gtest.h>

#include <string>

#include "core/svg_plot.h"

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
    EXPECT_EQ(count(svg, "<circle"), 3);             // a's only
    EXPECT_EQ(count(svg, "stroke-dasharray"), 2);    // b's curve and its legend line
    EXPECT_NE(svg.find("points=\"70,"), std::string::npos);  // x = 0 at the left edge
}

}  // namespace
}  // namespace psdr
