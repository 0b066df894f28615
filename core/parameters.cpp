#include <psdr/core/parameters.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <psdr/core/error.h>
#include <psdr/core/suggest.h>

namespace psdr {
namespace {

struct KindName {
    const char* suffix;
    ParameterKind kind;
};
constexpr KindName kKinds[] = {{"albedo", ParameterKind::Albedo},
                               {"radiance", ParameterKind::Radiance},
                               {"vertices", ParameterKind::Vertices},
                               {"translate", ParameterKind::Translate},
                               {"rotate", ParameterKind::Rotate},
                               {"scale", ParameterKind::Scale},
                               {"displacement", ParameterKind::Displacement}};

std::vector<std::string> kindNames() {
    std::vector<std::string> names;
    for (const KindName& k : kKinds) names.push_back(k.suffix);
    return names;
}

template <class Items>
std::vector<std::string> namesOf(const Items& items) {
    std::vector<std::string> names;
    for (const auto& item : items) names.push_back(item.name);
    return names;
}

// "no shape named 'cwo' (did you mean 'cow'?) (shapes: cow, floor, light)".
std::string noneNamed(const char* what, const std::string& name, const std::vector<std::string>& existing) {
    return std::string("no ") + what + " named '" + name + "'" + didYouMean(name, existing) + " (" + what +
           "s: " + (existing.empty() ? std::string("none") : nameList(existing)) + ")";
}

int componentIndex(char c) {
    switch (c) {
        case 'x':
        case 'r':
            return 0;
        case 'y':
        case 'g':
            return 1;
        case 'z':
        case 'b':
            return 2;
        default:
            return -1;
    }
}

}  // namespace

std::string parameterBlockOf(const std::string& selector) {
    size_t end = 0;
    for (const KindName& k : kKinds) {
        const std::string suffix = std::string(".") + k.suffix;
        for (size_t at = selector.find(suffix); at != std::string::npos; at = selector.find(suffix, at + 1)) {
            const size_t after = at + suffix.size();
            if (after == selector.size() || selector[after] == '[' || selector[after] == '.')
                end = std::max(end, after);
        }
    }
    if (end > 0) return selector.substr(0, end);
    // No known kind: still cut an element or a one-letter component, so that the kind is what
    // the error names ("box.translte.x": unknown parameter 'translte').
    if (const size_t open = selector.find('['); open != std::string::npos) return selector.substr(0, open);
    const size_t last = selector.rfind('.');
    if (last != std::string::npos && last + 2 == selector.size() && selector.find('.') < last)
        return selector.substr(0, last);
    return selector;
}

ParameterSet::ParameterSet(const Scene& scene, const std::vector<std::string>& names, const std::string& source) {
    for (const std::string& name : names) {
        const std::string block = parameterBlockOf(name);
        const size_t dot = block.rfind('.');
        if (dot == std::string::npos)
            fail(source, name,
                 "expected <material>.albedo or <shape>.<radiance|vertices|translate|rotate|scale|displacement>");
        const std::string owner = block.substr(0, dot), what = block.substr(dot + 1);
        const KindName* kind = nullptr;
        for (const KindName& k : kKinds)
            if (what == k.suffix) kind = &k;
        if (!kind)
            fail(source, name,
                 "unknown parameter '" + what + "'" + didYouMean(what, kindNames()) +
                     " (albedo, radiance, vertices, translate, rotate, scale, displacement)");
        if (block != name)
            fail(source, name,
                 "selects part of " + block + "; a parameter is optimised whole (give '" + block +
                     "': single components and elements cannot be chosen)");
        if (find(name)) fail(source, name, "parameter given twice");

        Parameter p{name, kind->kind, -1, ad::ParamIndex(size_), 0};
        if (p.kind == ParameterKind::Albedo) {
            p.target = scene.findMaterial(owner);
            if (p.target < 0) fail(source, name, noneNamed("material", owner, namesOf(scene.materials)));
            const Texture& albedo = scene.materials[size_t(p.target)].albedo;
            p.count = albedo.isConstant() ? 3u : uint32_t(3 * albedo.image()->pixelCount());
        } else {
            p.target = scene.findShape(owner);
            if (p.target < 0) fail(source, name, noneNamed("shape", owner, namesOf(scene.shapes)));
            const Shape& shape = scene.shapes[size_t(p.target)];
            switch (p.kind) {
                case ParameterKind::Radiance:
                    if (shape.emitter < 0) fail(source, name, "shape '" + owner + "' is not an emitter");
                    p.count = 3;
                    break;
                case ParameterKind::Vertices:
                    p.count = uint32_t(3 * shape.mesh.objectPositions.size());
                    break;
                case ParameterKind::Displacement:
                    p.count = uint32_t(shape.mesh.objectPositions.size());
                    break;
                case ParameterKind::Rotate:
                    p.count = 1;
                    break;
                default:
                    p.count = 3;
                    break;
            }
            if ((p.kind == ParameterKind::Translate || p.kind == ParameterKind::Rotate ||
                 p.kind == ParameterKind::Scale) &&
                shape.mesh.transform.matrix)
                fail(source, name,
                     "shape '" + owner + "' has a matrix transform; give it translate/rotate/scale to optimise them");
        }
        const ParameterKind other =
            p.kind == ParameterKind::Vertices ? ParameterKind::Displacement : ParameterKind::Vertices;
        if ((p.kind == ParameterKind::Vertices || p.kind == ParameterKind::Displacement) &&
            base(other, p.target) != ad::kNoParam)
            fail(source, name, "a shape's vertices and displacement cannot both be parameters");
        size_ += p.count;
        parameters_.push_back(std::move(p));
    }
}

bool ParameterSet::movesGeometry() const {
    for (const Parameter& p : parameters_)
        if (p.movesGeometry()) return true;
    return false;
}

const Parameter* ParameterSet::find(const std::string& name) const {
    for (const Parameter& p : parameters_)
        if (p.name == name) return &p;
    return nullptr;
}

const Parameter& ParameterSet::owner(ad::ParamIndex index) const {
    for (const Parameter& p : parameters_)
        if (index >= p.base && index < p.base + p.count) return p;
    throw std::out_of_range("ParameterSet::owner: index " + std::to_string(index) + " beyond " + std::to_string(size_));
}

ad::ParamIndex ParameterSet::base(ParameterKind kind, int target) const {
    for (const Parameter& p : parameters_)
        if (p.kind == kind && p.target == target) return p.base;
    return ad::kNoParam;
}

// The storage a block reads and writes, as consecutive floats.
static std::span<float> storage(Scene& scene, const Parameter& p) {
    auto floats = [](auto& v) { return std::span<float>(reinterpret_cast<float*>(&v), sizeof(v) / sizeof(float)); };
    switch (p.kind) {
        case ParameterKind::Albedo: {
            Texture& albedo = scene.materials[size_t(p.target)].albedo;
            if (albedo.isConstant()) return floats(albedo.constant());
            std::vector<Color>& texels = albedo.image()->pixels();
            return std::span<float>(reinterpret_cast<float*>(texels.data()), 3 * texels.size());
        }
        case ParameterKind::Radiance:
            return floats(scene.emitters[size_t(scene.shapes[size_t(p.target)].emitter)].radiance);
        case ParameterKind::Vertices: {
            std::vector<Vec3>& v = scene.shapes[size_t(p.target)].mesh.objectPositions;
            return std::span<float>(reinterpret_cast<float*>(v.data()), 3 * v.size());
        }
        case ParameterKind::Translate:
            return floats(scene.shapes[size_t(p.target)].mesh.transform.translate);
        case ParameterKind::Rotate:
            return floats(scene.shapes[size_t(p.target)].mesh.transform.angleDegrees);
        case ParameterKind::Scale:
            return floats(scene.shapes[size_t(p.target)].mesh.transform.scale);
        case ParameterKind::Displacement: {
            TriangleMesh& mesh = scene.shapes[size_t(p.target)].mesh;
            if (!mesh.displacement)
                fail(scene.source, p.name, "displacement is not enabled on this shape (DifferentiableScene does it)");
            return mesh.displacement->heights;
        }
    }
    return {};
}

std::vector<float> ParameterSet::values(const Scene& scene) const {
    std::vector<float> out(size_);
    for (const Parameter& p : parameters_) {
        const std::span<float> s = storage(const_cast<Scene&>(scene), p);
        std::copy(s.begin(), s.end(), out.begin() + p.base);
    }
    return out;
}

void ParameterSet::checkValue(ad::ParamIndex index, float value, const std::string& source) const {
    const Parameter& p = owner(index);
    if (!std::isfinite(value)) fail(source, p.name, "value " + std::to_string(index - p.base) + " is not finite");
    if (value < 0.0f && (p.kind == ParameterKind::Radiance || p.kind == ParameterKind::Albedo)) {
        std::ostringstream text;
        text << "must not be negative (got " << value << ")";
        fail(source, p.name, text.str());
    }
}

void ParameterSet::setValues(Scene& scene, std::span<const float> values) const {
    if (values.size() != size_) fail("", "parameters", "expected " + std::to_string(size_) + " values");
    for (const Parameter& p : parameters_) {
        const std::span<float> s = storage(scene, p);
        std::copy(values.begin() + p.base, values.begin() + p.base + p.count, s.begin());
    }
}

ad::ParamIndex ParameterSet::scalarIndex(const std::string& selector) const {
    // "NAME", then "[i]" and/or ".c".
    const std::string name = parameterBlockOf(selector);
    const Parameter* p = find(name);
    if (!p) fail("--param", selector, "not a selected parameter");
    const bool colour = p->kind == ParameterKind::Albedo || p->kind == ParameterKind::Radiance;
    std::string rest = selector.substr(name.size());
    long element = -1;
    if (!rest.empty() && rest[0] == '[') {
        const size_t close = rest.find(']');
        const std::string digits = rest.substr(1, close == std::string::npos ? std::string::npos : close - 1);
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), element);
        if (close == std::string::npos || error != std::errc() || end != digits.data() + digits.size() || element < 0)
            fail("--param", selector, "bad element index '" + digits + "' (a whole number in [])");
        rest = rest.substr(close + 1);
    }
    int component = -1;
    if (!rest.empty()) {
        const std::string c = rest.substr(1);
        if (rest[0] != '.' || c.size() != 1 || componentIndex(c[0]) < 0)
            fail("--param", selector,
                 "'" + (rest[0] == '.' ? c : rest) + "' is not a component of " + p->name + " (" +
                     (p->count == 1 ? std::string("it is a single number")
                      : colour      ? "r, g or b"
                                    : "x, y or z") +
                     ")");
        component = componentIndex(c[0]);
    }
    const bool perVertex = p->kind == ParameterKind::Vertices || p->kind == ParameterKind::Displacement;
    const long elements = p->kind == ParameterKind::Displacement ? long(p->count) : long(p->count / 3);
    const bool array = perVertex || p->count > 3;
    const std::string range =
        "i in [0, " + std::to_string(elements - 1) + "]" +
        (p->kind == ParameterKind::Albedo ? " (" + std::to_string(elements) + " texels, row-major)" : "");
    if (array && element >= elements)
        fail("--param", selector, "element index " + std::to_string(element) + " out of range: " + range);
    if (p->kind == ParameterKind::Displacement) {
        if (component >= 0 || element < 0) fail("--param", selector, "pick a vertex: " + p->name + "[i] with " + range);
        return p->base + ad::ParamIndex(element);
    }
    if (p->count == 1) {
        if (component > 0 || element >= 0) fail("--param", selector, p->name + " is a single number");
        return p->base;
    }
    const char* letters = colour ? "rgb" : "xyz";
    if (component < 0)
        fail("--param", selector,
             "pick one component: " + p->name + (array ? "[i]" : "") + "." + letters[0] + "|" + letters[1] + "|" +
                 letters[2]);
    if (array && element < 0)
        fail("--param", selector, "pick an element: " + p->name + "[i]." + letters[component] + " with " + range);
    if (!array && element >= 0) fail("--param", selector, p->name + " has no elements");
    return p->base + ad::ParamIndex(3 * std::max(element, 0L) + component);
}

}  // namespace psdr
