#include "reproducible_output.h"

#include <cmath>
#include <cstdio>
#include <psdr/core/error.h>

namespace psdr::paper_scenes {
namespace {

constexpr size_t kLineWidth = 100;

std::string scalarText(const Json& value) {
    if (value.is_number_float()) return formatNumber(value.get<double>());
    return value.dump();  // integers, strings (escaped), booleans, null
}

std::string inlineText(const Json& value) {
    if (value.is_primitive()) return scalarText(value);
    const bool object = value.is_object();
    std::string text = object ? "{" : "[";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) text += ", ";
        first = false;
        if (object) text += Json(it.key()).dump() + ": ";
        text += inlineText(*it);
    }
    return text + (object ? "}" : "]");
}

// `prefix` (the member's key, if any) is already written at `indent`.
void layout(const Json& value, size_t indent, size_t prefixWidth, std::string& out) {
    const std::string flat = inlineText(value);
    if (value.is_primitive() || value.empty() || indent + prefixWidth + flat.size() <= kLineWidth) {
        out += flat;
        return;
    }
    const bool object = value.is_object();
    const std::string inner(indent + 2, ' ');
    out += object ? "{\n" : "[\n";
    size_t remaining = value.size();
    for (auto it = value.begin(); it != value.end(); ++it) {
        out += inner;
        std::string key = object ? Json(it.key()).dump() + ": " : "";
        out += key;
        layout(*it, indent + 2, key.size(), out);
        out += --remaining > 0 ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + (object ? "}" : "]");
}

}  // namespace

std::string formatNumber(double value) {
    if (!std::isfinite(value)) fail("", "", "generated a non-finite number");
    if (std::abs(value) < 5e-7) return "0";
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", value);
    return text;
}

std::string layoutJson(const Json& value) {
    std::string out;
    layout(value, 0, 0, out);
    return out + "\n";
}

}  // namespace psdr::paper_scenes
