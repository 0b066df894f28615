#include "core/parameters.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include "core/error.h"

namespace psdr {
namespace {

struct KindName {
    const char* suffix;
    ParameterKind kind;
};
constexpr KindName kKinds[] = {{"albedo", ParameterKind::Albedo},       {"radiance", ParameterKind::Radiance},
                               {"vertices", ParameterKind::Vertices},   {"translate", ParameterKind::Translate},
                               {"rotate", ParameterKind::Rotate},       {"scale", ParameterKind::Scale},
                               {"displacement", ParameterKind::Displacement}};

int componentIndex(char c) {
    switch (c) {
        case 'x': case 'r': return 0;
        case 'y': case 'g': return 1;
        case 'z': case 'b': return 2;
        default: return -1;
    }
}

}  // namespace

ParameterSet::ParameterSet(const Scene& scene, const std::vector<std::string>& names, const std::string& source) {
    for (const std::string& name : names) {
        const size_t dot = name.rfind('.');
        if (dot == std::string::npos) fail(source, name, "expected <material>.albedo or <shape>.<radiance|vertices|translate|rotate|scale|displacement>");
        const std::string owner = name.substr(0, dot), what = name.substr(dot + 1);
        const KindName* kind = nullptr;
        for (const KindName& k : kKinds)
            if (what == k.suffix) kind = &k;
        if (!kind) fail(source, name, "unknown parameter '" + what + "' (albedo, radiance, vertices, translate, rotate, scale, displacement)");
        if (find(name)) fail(source, name, "parameter given twice");

        Parameter p{name, kind->kind, -1, ad::ParamIndex(size_), 0};
        if (p.kind == ParameterKind::Albedo) {
            p.target = scene.findMaterial(owner);
            if (p.target < 0) fail(source, name, "no material named '" + owner + "'");
            const Texture& albedo = scene.materials[size_t(p.target)].albedo;
            p.count = albedo.isConstant() ? 3u : uint32_t(3 * albedo.image()->pixelCount());
        } else {
            p.target = scene.findShape(owner);
            if (p.target < 0) fail(source, name, "no shape named '" + owner + "'");
            const Shape& shape = scene.shapes[size_t(p.target)];
            switch (p.kind) {
                case ParameterKind::Radiance:
                    if (shape.emitter < 0) fail(source, name, "shape '" + owner + "' is not an emitter");
                    p.count = 3;
                    break;
                case ParameterKind::Vertices: p.count = uint32_t(3 * shape.mesh.objectPositions.size()); break;
                case ParameterKind::Displacement: p.count = uint32_t(shape.mesh.objectPositions.size()); break;
                case ParameterKind::Rotate: p.count = 1; break;
                default: p.count = 3; break;
            }
            if ((p.kind == ParameterKind::Translate || p.kind == ParameterKind::Rotate || p.kind == ParameterKind::Scale) &&
                shape.mesh.transform.matrix)
                fail(source, name, "shape '" + owner + "' has a matrix transform; give it translate/rotate/scale to optimise them");
        }
        const ParameterKind other = p.kind == ParameterKind::Vertices ? ParameterKind::Displacement : ParameterKind::Vertices;
        if ((p.kind == ParameterKind::Vertices || p.kind == ParameterKind::Displacement) && base(other, p.target) != ad::kNoParam)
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
        case ParameterKind::Radiance: return floats(scene.emitters[size_t(scene.shapes[size_t(p.target)].emitter)].radiance);
        case ParameterKind::Vertices: {
            std::vector<Vec3>& v = scene.shapes[size_t(p.target)].mesh.objectPositions;
            return std::span<float>(reinterpret_cast<float*>(v.data()), 3 * v.size());
        }
        case ParameterKind::Translate: return floats(scene.shapes[size_t(p.target)].mesh.transform.translate);
        case ParameterKind::Rotate: return floats(scene.shapes[size_t(p.target)].mesh.transform.angleDegrees);
        case ParameterKind::Scale: return floats(scene.shapes[size_t(p.target)].mesh.transform.scale);
        case ParameterKind::Displacement: {
            TriangleMesh& mesh = scene.shapes[size_t(p.target)].mesh;
            if (!mesh.displacement) fail(scene.source, p.name, "displacement is not enabled on this shape (DifferentiableScene does it)");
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
    // Split "NAME[i].c" / "NAME.c" / "NAME".
    std::string name = selector;
    int component = -1;
    if (name.size() > 2 && name[name.size() - 2] == '.' && componentIndex(name.back()) >= 0) {
        component = componentIndex(name.back());
        name.resize(name.size() - 2);
    }
    long element = -1;
    if (const size_t open = name.find('['); open != std::string::npos && name.back() == ']') {
        const std::string digits = name.substr(open + 1, name.size() - open - 2);
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), element);
        if (error != std::errc() || end != digits.data() + digits.size() || element < 0)
            fail("--param", selector, "bad element index");
        name.resize(open);
    }
    const Parameter* p = find(name);
    if (!p) fail("--param", selector, "not a selected parameter");
    if (p->kind == ParameterKind::Displacement) {
        if (component >= 0 || element < 0) fail("--param", selector, "pick a vertex: " + p->name + "[i]");
        if (element >= long(p->count)) fail("--param", selector, "element index out of range");
        return p->base + ad::ParamIndex(element);
    }
    if (p->count == 1) {
        if (component > 0 || element >= 0) fail("--param", selector, p->name + " is a single number");
        return p->base;
    }
    if (component < 0) fail("--param", selector, "pick one component: " + p->name + ".x|y|z (or .r|g|b)");
    const bool array = p->kind == ParameterKind::Vertices || p->count > 3;
    if (array && element < 0) fail("--param", selector, "pick an element: " + p->name + "[i]." + "xyz"[component]);
    if (!array && element >= 0) fail("--param", selector, p->name + " has no elements");
    const long offset = 3 * std::max(element, 0L) + component;
    if (offset >= long(p->count)) fail("--param", selector, "element index out of range");
    return p->base + ad::ParamIndex(offset);
}

}  // namespace psdr
