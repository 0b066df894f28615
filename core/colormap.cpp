#include <psdr/core/colormap.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace psdr {
namespace {

// sRGB control points (ColorBrewer YlOrRd and Blues, starting at white), evenly spaced in t.
constexpr std::array<std::array<float, 3>, 5> kWarm = {
    {{255, 255, 255}, {254, 217, 118}, {253, 141, 60}, {227, 26, 28}, {128, 0, 38}}};
constexpr std::array<std::array<float, 3>, 5> kCool = {
    {{255, 255, 255}, {198, 219, 239}, {107, 174, 214}, {33, 113, 181}, {8, 48, 107}}};

// t in [0, 1] along a one-sided ramp, interpolated in sRGB and returned linear.
Color ramp(const std::array<std::array<float, 3>, 5>& points, float t) {
    const float s = std::clamp(t, 0.0f, 1.0f) * float(points.size() - 1);
    const size_t i = std::min(size_t(s), points.size() - 2);
    const float f = s - float(i);
    Color c;
    for (int k = 0; k < 3; ++k) c[k] = srgbToLinear(((1.0f - f) * points[i][k] + f * points[i + 1][k]) / 255.0f);
    return c;
}

// A 3×5 bitmap font of what the labels need: one row a byte, bit 2 the left column.
struct Glyph {
    char c;
    std::array<uint8_t, 5> rows;
};
constexpr std::array<Glyph, 14> kGlyphs = {{{'0', {7, 5, 5, 5, 7}},
                                            {'1', {2, 6, 2, 2, 7}},
                                            {'2', {7, 1, 7, 4, 7}},
                                            {'3', {7, 1, 7, 1, 7}},
                                            {'4', {5, 5, 7, 1, 1}},
                                            {'5', {7, 4, 7, 1, 7}},
                                            {'6', {7, 4, 7, 5, 7}},
                                            {'7', {7, 1, 1, 1, 1}},
                                            {'8', {7, 5, 7, 5, 7}},
                                            {'9', {7, 5, 7, 1, 7}},
                                            {'-', {0, 0, 7, 0, 0}},
                                            {'+', {0, 2, 7, 2, 0}},
                                            {'.', {0, 0, 0, 0, 2}},
                                            {'e', {0, 3, 7, 4, 3}}}};

int textWidth(const std::string& text, int font) { return text.empty() ? 0 : int(text.size()) * 4 * font - font; }

// Draws `text` in black with its top-left corner at (x, y); characters without a glyph are blank.
void drawText(Image& image, const std::string& text, int x, int y, int font) {
    for (char c : text) {
        const auto glyph = std::find_if(kGlyphs.begin(), kGlyphs.end(), [c](const Glyph& g) { return g.c == c; });
        if (glyph != kGlyphs.end())
            for (int row = 0; row < 5 * font; ++row)
                for (int col = 0; col < 3 * font; ++col)
                    if (glyph->rows[size_t(row / font)] & (4 >> (col / font))) {
                        const int px = x + col, py = y + row;
                        if (px >= 0 && px < image.width() && py >= 0 && py < image.height())
                            image(px, py) = Color(0.0f);
                    }
        x += 4 * font;
    }
}

// The dimmed grey a forward pixel shows under the false colour: its display luminance squeezed
// into [0.3, 0.85], so that both the red/blue tints and the white zero stay distinguishable.
Color dimmed(const Color& forward) {
    const float display = linearToSrgb(std::clamp(luminance(forward), 0.0f, 1.0f));
    return Color(srgbToLinear(0.3f + 0.55f * (std::isfinite(display) ? display : 0.0f)));
}

}  // namespace

const char* colourMapName(ColourMap map) {
    switch (map) {
        case ColourMap::Positive:
            return "positive";
        case ColourMap::Negative:
            return "negative";
        default:
            return "diverging";
    }
}

float robustSignedScale(const Image& image) {
    std::vector<float> magnitudes;
    magnitudes.reserve(image.pixelCount());
    for (const Color& c : image.pixels())
        if (const float m = std::abs(average(c)); std::isfinite(m) && m > 0.0f) magnitudes.push_back(m);
    if (magnitudes.empty()) return 0.0f;
    const size_t k = std::min(magnitudes.size() - 1, size_t(0.99 * double(magnitudes.size())));
    std::nth_element(magnitudes.begin(), magnitudes.begin() + long(k), magnitudes.end());
    return magnitudes[k];
}

ColourMap chooseColourMap(const Image& image) {
    bool positive = false, negative = false;
    for (const Color& c : image.pixels()) {
        const float v = average(c);
        if (!std::isfinite(v)) continue;
        positive = positive || v > 0.0f;
        negative = negative || v < 0.0f;
    }
    if (positive && !negative) return ColourMap::Positive;
    if (negative && !positive) return ColourMap::Negative;
    return ColourMap::Diverging;
}

Color falseColour(float v, float scale, ColourMap map) {
    const float t = v / scale;
    if (!(scale > 0.0f) || !std::isfinite(t)) return Color(1.0f);
    switch (map) {
        case ColourMap::Positive:
            return ramp(kWarm, t);
        case ColourMap::Negative:
            return ramp(kCool, -t);
        default: {
            const Color red(0.8f, 0.02f, 0.02f), blue(0.02f, 0.1f, 0.8f);
            return glm::mix(Color(1.0f), t > 0.0f ? red : blue, std::min(std::abs(t), 1.0f));
        }
    }
}

ColourBarLayout colourBarLayout(int imageWidth) {
    ColourBarLayout l;
    l.width = std::max(imageWidth, ColourBarLayout::kMinBarWidth);
    l.font = std::max(1, l.width / 256);
    l.rampTop = 3 * l.font;
    l.rampHeight = 8 * l.font;
    // ramp, ticks (2), gap (1), digits (5), margin (2)
    l.height = l.rampTop + l.rampHeight + 10 * l.font;
    l.x0 = 3 * l.font;
    l.x1 = l.width - 1 - 3 * l.font;
    l.x1 -= (l.x1 - l.x0) % 2;  // an odd number of columns: the middle one is exactly the middle value
    return l;
}

std::string colourBarLabel(double value) {
    if (value == 0.0) return "0";
    char text[32];
    std::snprintf(text, sizeof(text), "%+.3g", value);
    return text;
}

Image derivativePicture(const Image& image, float scale, ColourMap map, const Image* context) {
    const ColourBarLayout bar = colourBarLayout(image.width());
    const int h = image.height();
    Image out(bar.width, h + bar.height, Color(1.0f));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < image.width(); ++x) {
            const float v = average(image(x, y));
            const Color colour = falseColour(v, scale, map);
            if (!context) {
                out(x, y) = colour;
                continue;
            }
            // Saturated values show the map's colour; near zero the dimmed forward image.
            const float weight = scale > 0.0f && std::isfinite(v / scale) ? std::min(std::abs(v / scale), 1.0f) : 0.0f;
            out(x, y) = glm::mix(dimmed((*context)(x, y)), colour, weight);
        }

    // The ramp from the lowest to the highest value of the map, ticks at its ends and middle.
    const double lo = map == ColourMap::Positive ? 0.0 : -double(scale),
                 hi = map == ColourMap::Negative ? 0.0 : double(scale);
    for (int x = bar.x0; x <= bar.x1; ++x) {
        const double v = lo + (hi - lo) * double(x - bar.x0) / double(bar.x1 - bar.x0);
        const Color colour = falseColour(float(v), scale, map);
        for (int y = 0; y < bar.rampHeight; ++y) out(x, h + bar.rampTop + y) = colour;
    }
    const int tickTop = h + bar.rampTop + bar.rampHeight, textTop = tickTop + 3 * bar.font;
    const int xs[3] = {bar.x0, (bar.x0 + bar.x1) / 2, bar.x1};
    const double values[3] = {lo, 0.5 * (lo + hi), hi};
    for (int i = 0; i < 3; ++i) {
        const int tickLeft = xs[i] - (i == 2 ? bar.font - 1 : 0);  // the right tick ends at the ramp's last column
        for (int y = 0; y < 2 * bar.font; ++y)
            for (int dx = 0; dx < bar.font; ++dx)
                out(std::min(tickLeft + dx, bar.width - 1), tickTop + y) = Color(0.0f);
        // Left label starts at the left end, right label ends at the right end, middle is centred.
        const std::string label = colourBarLabel(scale > 0.0f ? values[i] : 0.0);
        const int w = textWidth(label, bar.font);
        const int x = i == 0 ? bar.x0 : i == 1 ? xs[1] - w / 2 : bar.x1 + 1 - w;
        drawText(out, label, x, textTop, bar.font);
    }
    return out;
}

}  // namespace psdr
