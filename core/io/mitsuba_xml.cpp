#include <psdr/core/io/mitsuba_xml.h>

#include <glm/gtc/matrix_transform.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <psdr/core/error.h>
#include <psdr/core/input_file.h>
#include <psdr/core/suggest.h>
#include <psdr/core/transform.h>

namespace psdr::mitsuba {

void fail(const Location& where, const std::string& problem) {
    psdr::fail(where.file, where.line > 0 ? "line " + std::to_string(where.line) : "", problem);
}

void warn(const Location& where, const std::string& problem) {
    std::cerr << where.file << ':' << where.line << ": warning: " << problem << '\n';
}

// ---- typed queries ----------------------------------------------------------------------------

std::string Object::describe() const { return "<" + tag + (type.empty() ? "" : " type=\"" + type + "\"") + ">"; }

const Property* Object::find(const std::string& name) const {
    for (const auto& [key, property] : properties)
        if (key == name) {
            property.used = true;
            return &property;
        }
    return nullptr;
}

namespace {

template <class T, class Read>
T query(const Object& o, const std::string& name, const std::optional<T>& fallback,
        std::initializer_list<Property::Kind> kinds, const char* expected, Read read) {
    const Property* p = o.find(name);
    if (!p) {
        if (fallback) return *fallback;
        fail(o.where, o.describe() + " needs the property '" + name + "'");
    }
    if (std::find(kinds.begin(), kinds.end(), p->kind) == kinds.end())
        fail(p->where, "property '" + name + "' of " + o.describe() + " must be " + expected);
    return read(*p);
}

}  // namespace

double Object::number(const std::string& name, std::optional<double> fallback) const {
    return query<double>(*this, name, fallback, {Property::Kind::Float, Property::Kind::Integer}, "a <float>",
                         [](const Property& p) { return p.number; });
}

int Object::integer(const std::string& name, std::optional<int> fallback) const {
    return query<int>(*this, name, fallback, {Property::Kind::Integer}, "an <integer>", [&](const Property& p) {
        if (std::abs(p.number) > 1e9) fail(p.where, "integer '" + name + "' is out of range");
        return int(p.number);
    });
}

bool Object::boolean(const std::string& name, std::optional<bool> fallback) const {
    return query<bool>(*this, name, fallback, {Property::Kind::Boolean}, "a <boolean>",
                       [](const Property& p) { return p.boolean; });
}

std::string Object::string(const std::string& name, std::optional<std::string> fallback) const {
    return query<std::string>(*this, name, fallback, {Property::Kind::String}, "a <string>",
                              [](const Property& p) { return p.string; });
}

Vec3 Object::vector(const std::string& name, std::optional<Vec3> fallback) const {
    return query<Vec3>(*this, name, fallback, {Property::Kind::Vector}, "a <point> or <vector>",
                       [](const Property& p) { return p.vector; });
}

Mat4 Object::transform(const std::string& name) const {
    return query<Mat4>(*this, name, Mat4(1.0f), {Property::Kind::Transform}, "a <transform>",
                       [](const Property& p) { return p.matrix; });
}

std::vector<const Object*> Object::nested(const std::string& objectTag) const {
    std::vector<const Object*> found;
    for (const auto& child : children)
        if (child->tag == objectTag) found.push_back(child.get());
    for (const auto& [name, property] : properties)
        if (property.kind == Property::Kind::Object && property.object->tag == objectTag) {
            property.used = true;
            found.push_back(property.object.get());
        }
    return found;
}

void Object::ignore(std::initializer_list<const char*> names) const {
    for (const char* name : names) find(name);
}

void Object::warnUnused() const {
    for (const auto& [name, property] : properties)
        if (!property.used)
            warn(property.where, "property '" + name + "' of " + describe() + " is not supported; ignored");
}

std::filesystem::path resolveFile(const Document& document, const Property& filename) {
    const std::filesystem::path file = filename.string;
    if (file.is_absolute()) {
        if (!fileExists(file)) fail(filename.where, "file not found: " + file.string());
        return file;
    }
    std::vector<std::filesystem::path> candidates = {document.directory,
                                                     std::filesystem::path(filename.where.file).parent_path()};
    candidates.insert(candidates.end(), document.searchPaths.begin(), document.searchPaths.end());
    for (const std::filesystem::path& dir : candidates)
        if (fileExists(dir / file)) return dir / file;
    fail(filename.where, "file not found: " + file.string() + " (looked in " + document.directory.string() + ")");
}

// ---- parsing ----------------------------------------------------------------------------------

namespace {

// A file the scene names (an include, a spectrum), read as every input is; its problems are
// reported at `where`, after `what`.
std::string readNamedFile(const Location& where, const std::string& what, const std::filesystem::path& path) {
    try {
        return readInputFile(path);
    } catch (const Error& e) {
        fail(where, what + " " + e.what());
    }
}

// One XML file being parsed: its text (for line numbers) and its format version.
struct SourceFile {
    std::string path, text;
    std::vector<size_t> lineStarts;
    bool camelCaseNames = false;  // Mitsuba 0.x names ("toWorld") are upgraded to "to_world"

    int line(ptrdiff_t offset) const {
        if (offset < 0) return 0;
        return int(std::upper_bound(lineStarts.begin(), lineStarts.end(), size_t(offset)) - lineStarts.begin());
    }
};

std::string camelToSnake(const std::string& name) {
    std::string out;
    for (char c : name) {
        if (std::isupper(static_cast<unsigned char>(c))) {
            out += '_';
            out += char(std::tolower(static_cast<unsigned char>(c)));
        } else {
            out += c;
        }
    }
    return out;
}

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// "1, 2 3" → {"1", "2", "3"}: Mitsuba lists are separated by commas and/or whitespace.
std::vector<std::string> splitList(const std::string& s) {
    std::string spaced = s;
    std::replace(spaced.begin(), spaced.end(), ',', ' ');
    std::istringstream in(spaced);
    std::vector<std::string> tokens;
    for (std::string token; in >> token;) tokens.push_back(token);
    return tokens;
}

double parseNumber(const std::string& text, const Location& where) {
    const std::string t = trim(text);
    double value = 0.0;
    const char* end = t.data() + t.size();
    const auto [ptr, ec] = std::from_chars(t.data() + (!t.empty() && t[0] == '+'), end, value);
    if (t.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
        fail(where, "'" + text + "' is not a finite number");
    // Every number becomes a float: beyond its range it would be infinite.
    if (std::abs(value) > double(std::numeric_limits<float>::max()))
        fail(where, "'" + text + "' is out of the float range (|x| above 3.4e38)");
    return value;
}

std::vector<double> parseNumbers(const std::string& text, const Location& where) {
    std::vector<double> values;
    for (const std::string& token : splitList(text)) values.push_back(parseNumber(token, where));
    return values;
}

Vec3 parseVec3(const std::string& text, const Location& where) {
    const std::vector<double> v = parseNumbers(text, where);
    if (v.size() != 3) fail(where, "expected 3 numbers, got '" + text + "'");
    return Vec3(float(v[0]), float(v[1]), float(v[2]));
}

// Mitsuba's look-at frame: camera-space x = up × dir ("left"), y = dir × left, z = dir.
Mat4 lookAt(const Vec3& origin, const Vec3& target, const Vec3& up, const Location& where) {
    if (glm::length(target - origin) == 0.0f) fail(where, "lookat: target equals origin");
    const Vec3 dir = glm::normalize(target - origin);
    const Vec3 left = glm::cross(up, dir);
    if (glm::length(left) < 1e-6f) fail(where, "lookat: up is parallel to the view direction");
    const Vec3 l = glm::normalize(left);
    Mat4 m(1.0f);
    m[0] = Vec4(l, 0.0f);
    m[1] = Vec4(glm::cross(dir, l), 0.0f);
    m[2] = Vec4(dir, 0.0f);
    m[3] = Vec4(origin, 1.0f);
    return m;
}

class Parser {
public:
    // The defines are in place before any <default>, which then does not replace them.
    explicit Parser(const std::map<std::string, std::string>& defines) : parameters_(defines) {}

    Document run(const std::filesystem::path& path) {
        document_.directory = path.parent_path();
        auto scene = std::make_shared<Object>();
        scene->tag = "scene";
        scene->where = {path.string(), 0};
        parseFile(path, *scene, std::nullopt);
        checkDefines(path);
        created_.push_back(scene);
        rejectReferenceCycles();
        resolveReferences();
        document_.scene = scene;
        return document_;
    }

private:
    // Every define must name a parameter of the file: a misspelt -D would otherwise change nothing.
    void checkDefines(const std::filesystem::path& path) const {
        const std::vector<std::string> known(declared_.begin(), declared_.end());
        for (const auto& [name, value] : parameters_)
            if (!declared_.contains(name) && !used_.contains(name))
                psdr::fail(path.string(), "-D",
                           "'" + name + "' is not a parameter of the scene" + didYouMean(name, known) +
                               (known.empty() ? " (it declares no <default> parameters)"
                                              : " (its <default> parameters: " + nameList(known) + ")"));
    }

    void parseFile(const std::filesystem::path& path, Object& into, const std::optional<Location>& includedFrom) {
        const std::string name = path.string();
        SourceFile file;
        file.path = name;
        file.text = includedFrom ? readNamedFile(*includedFrom, "included file", path) : readInputFile(path);
        file.lineStarts.push_back(0);
        for (size_t i = 0; i < file.text.size(); ++i)
            if (file.text[i] == '\n') file.lineStarts.push_back(i + 1);

        pugi::xml_document xml;
        const pugi::xml_parse_result result = xml.load_buffer(file.text.data(), file.text.size());
        if (!result) fail({name, file.line(result.offset)}, std::string("malformed XML: ") + result.description());
        const pugi::xml_node root = xml.document_element();
        if (std::string(root.name()) != "scene")
            fail(at(root, file), "the root element must be <scene>, not <" + std::string(root.name()) + ">");
        checkAttributes(root, file, {"version"});
        const std::string version = attribute(root, file, "version");
        int major = 0;
        if (std::from_chars(version.data(), version.data() + version.size(), major).ec != std::errc())
            fail(at(root, file), "bad version '" + version + "'");
        file.camelCaseNames = major < 2;

        const std::filesystem::path canonical = std::filesystem::weakly_canonical(path);
        includeStack_.push_back(canonical);
        parseChildren(root, into, file);
        includeStack_.pop_back();
    }

    Location at(const pugi::xml_node& node, const SourceFile& file) const {
        return {file.path, file.line(node.offset_debug())};
    }

    void checkAttributes(const pugi::xml_node& node, const SourceFile& file,
                         std::initializer_list<const char*> allowed) const {
        for (const pugi::xml_attribute& a : node.attributes())
            if (std::none_of(allowed.begin(), allowed.end(), [&](const char* s) { return std::string(s) == a.name(); }))
                fail(at(node, file), "unexpected attribute '" + std::string(a.name()) + "' on <" + node.name() + ">");
    }

    // An attribute's value with $parameters substituted; required unless a fallback is given.
    std::string attribute(const pugi::xml_node& node, const SourceFile& file, const char* name,
                          std::optional<std::string> fallback = std::nullopt) const {
        const pugi::xml_attribute a = node.attribute(name);
        if (!a) {
            if (fallback) return *fallback;
            fail(at(node, file), "<" + std::string(node.name()) + "> needs the attribute '" + name + "'");
        }
        return substitute(a.value(), at(node, file));
    }

    std::string substitute(const std::string& text, const Location& where) const {
        std::string out;
        for (size_t i = 0; i < text.size(); ++i) {
            if (text[i] != '$') {
                out += text[i];
                continue;
            }
            size_t j = i + 1;
            while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
            const std::string name = text.substr(i + 1, j - i - 1);
            used_.insert(name);
            const auto it = parameters_.find(name);
            if (it == parameters_.end())
                fail(where, "undefined parameter '$" + name + "' (define it with <default name=\"" + name +
                                "\" value=\"...\"/>)");
            out += it->second;
            i = j - 1;
        }
        return out;
    }

    std::string propertyName(const pugi::xml_node& node, const SourceFile& file) const {
        const std::string name = attribute(node, file, "name");
        return file.camelCaseNames ? camelToSnake(name) : name;
    }

    // Objects and includes nest by recursion: the depth is bounded so that a deep file is an error,
    // not a stack overflow. Real scenes nest a few levels.
    static constexpr int kMaxDepth = 100;

    void parseChildren(const pugi::xml_node& node, Object& into, const SourceFile& file) {
        struct Level {
            int& depth;
            ~Level() { --depth; }
        } level{++depth_};
        if (depth_ > kMaxDepth) fail(at(node, file), "elements nest more than " + std::to_string(kMaxDepth) + " deep");
        for (const pugi::xml_node& child : node.children()) {
            if (child.type() != pugi::node_element) continue;
            const std::string tag = child.name();
            if (tag == "default") {
                checkAttributes(child, file, {"name", "value"});
                const std::string name = attribute(child, file, "name");
                declared_.insert(name);
                parameters_.try_emplace(name, attribute(child, file, "value"));
            } else if (tag == "include") {
                checkAttributes(child, file, {"filename"});
                include(child, into, file);
            } else if (tag == "path") {
                checkAttributes(child, file, {"value"});
                document_.searchPaths.push_back(std::filesystem::path(file.path).parent_path() /
                                                attribute(child, file, "value"));
            } else if (tag == "ref") {
                checkAttributes(child, file, {"id", "name"});
                // A placeholder until the whole file is read: Mitsuba allows references to later ids.
                auto placeholder = std::make_shared<Object>();
                placeholder->tag = "ref";
                placeholder->id = attribute(child, file, "id");
                placeholder->where = at(child, file);
                if (child.attribute("name")) {
                    Property p;
                    p.kind = Property::Kind::Object;
                    p.object = placeholder;
                    addProperty(into, propertyName(child, file), std::move(p), child, file);
                } else {
                    into.children.push_back(placeholder);
                }
            } else if (isObjectTag(tag)) {
                std::shared_ptr<Object> object = parseObject(child, file);
                if (child.attribute("name")) {
                    Property p;
                    p.kind = Property::Kind::Object;
                    p.object = object;
                    addProperty(into, propertyName(child, file), std::move(p), child, file);
                } else {
                    into.children.push_back(object);
                }
            } else {
                addProperty(into, propertyName(child, file), parseValue(child, file), child, file);
            }
        }
    }

    static bool isObjectTag(const std::string& tag) {
        static const char* const tags[] = {"bsdf",       "shape",   "emitter", "sensor", "film",  "sampler",
                                           "integrator", "texture", "rfilter", "medium", "phase", "volume"};
        return std::any_of(std::begin(tags), std::end(tags), [&](const char* t) { return tag == t; });
    }

    void addProperty(Object& into, const std::string& name, Property p, const pugi::xml_node& node,
                     const SourceFile& file) {
        p.where = at(node, file);
        for (const auto& [key, existing] : into.properties)
            if (key == name)
                fail(p.where, "property '" + name + "' is given twice (first at line " +
                                  std::to_string(existing.where.line) + ")");
        into.properties.emplace_back(name, std::move(p));
    }

    void include(const pugi::xml_node& node, Object& into, const SourceFile& file) {
        const Location where = at(node, file);
        const std::filesystem::path name = attribute(node, file, "filename");
        std::filesystem::path path = name;
        if (name.is_relative()) {
            path = std::filesystem::path(file.path).parent_path() / name;
            if (!fileExists(path)) path = document_.directory / name;
        }
        if (!fileExists(path)) fail(where, "included file not found: " + name.string());
        if (std::find(includeStack_.begin(), includeStack_.end(), std::filesystem::weakly_canonical(path)) !=
            includeStack_.end())
            fail(where, "recursive include of " + path.string());
        document_.searchPaths.push_back(path.parent_path());
        parseFile(path, into, where);
    }

    // Calls visit on each slot of `object` that holds an object: its children and its object
    // properties (a <ref> placeholder until resolveReferences).
    template <class O, class Visit>
    static void forEachObjectSlot(O& object, const Visit& visit) {
        for (auto& child : object.children) visit(child);
        for (auto& [name, property] : object.properties)
            if (property.kind == Property::Kind::Object) visit(property.object);
    }

    // An object that contains itself through <ref> has no finite meaning, and resolved it would be a
    // shared_ptr cycle that is never freed. Checked before resolving, so that no cycle is ever made.
    void rejectReferenceCycles() const {
        std::map<const Object*, bool> finished;  // absent: not visited; false: on the current path
        for (const std::shared_ptr<Object>& object : created_) visitReferences(*object, finished);
    }

    void visitReferences(const Object& object, std::map<const Object*, bool>& finished) const {
        if (!finished.try_emplace(&object, false).second) return;
        forEachObjectSlot(object, [&](const std::shared_ptr<const Object>& slot) {
            const Object* target = slot.get();
            if (slot->tag == "ref") {
                const auto it = objects_.find(slot->id);
                if (it == objects_.end()) return;  // resolveReferences reports it
                target = it->second.get();
            }
            if (const auto it = finished.find(target); it != finished.end() && !it->second)
                fail(slot->where, "reference to id '" + slot->id + "' makes a cycle: the " + target->describe() +
                                      " it names (" + target->where.file + " line " +
                                      std::to_string(target->where.line) + ") contains this reference");
            visitReferences(*target, finished);
        });
        finished[&object] = true;
    }

    void resolveReferences() {
        for (const std::shared_ptr<Object>& object : created_)
            forEachObjectSlot(*object, [&](std::shared_ptr<const Object>& slot) {
                if (slot->tag != "ref") return;
                const auto it = objects_.find(slot->id);
                if (it == objects_.end()) fail(slot->where, "reference to unknown id '" + slot->id + "'");
                slot = it->second;
            });
    }

    std::shared_ptr<Object> parseObject(const pugi::xml_node& node, const SourceFile& file) {
        checkAttributes(node, file, {"type", "id", "name"});
        auto object = std::make_shared<Object>();
        object->tag = node.name();
        object->type = attribute(node, file, "type");
        object->id = attribute(node, file, "id", "");
        object->where = at(node, file);
        parseChildren(node, *object, file);
        created_.push_back(object);
        if (!object->id.empty()) {
            const auto [it, inserted] = objects_.try_emplace(object->id, object);
            if (!inserted)
                fail(object->where, "id '" + object->id + "' is defined twice (first at " + it->second->where.file +
                                        " line " + std::to_string(it->second->where.line) + ")");
        }
        return object;
    }

    Property parseValue(const pugi::xml_node& node, const SourceFile& file) {
        const std::string tag = node.name();
        const Location where = at(node, file);
        Property p;
        if (tag == "float" || tag == "integer") {
            checkAttributes(node, file, {"name", "value"});
            const std::string value = trim(attribute(node, file, "value"));
            p.kind = tag == "float" ? Property::Kind::Float : Property::Kind::Integer;
            if (tag == "float") {
                p.number = parseNumber(value, where);
            } else {
                long long v = 0;
                const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
                if (value.empty() || ec != std::errc() || ptr != value.data() + value.size())
                    fail(where, "'" + value + "' is not an integer");
                p.number = double(v);
            }
        } else if (tag == "boolean") {
            checkAttributes(node, file, {"name", "value"});
            std::string value = trim(attribute(node, file, "value"));
            std::transform(value.begin(), value.end(), value.begin(), [](unsigned char c) { return std::tolower(c); });
            if (value != "true" && value != "false") fail(where, "'" + value + "' is not a boolean (true or false)");
            p.kind = Property::Kind::Boolean;
            p.boolean = value == "true";
        } else if (tag == "string") {
            checkAttributes(node, file, {"name", "value"});
            p.kind = Property::Kind::String;
            p.string = attribute(node, file, "value");
        } else if (tag == "rgb") {
            checkAttributes(node, file, {"name", "value"});
            const std::vector<double> v = parseNumbers(attribute(node, file, "value"), where);
            if (v.size() != 1 && v.size() != 3) fail(where, "<rgb> needs 1 or 3 numbers");
            p.kind = Property::Kind::Color;
            p.vector = v.size() == 1 ? Vec3(float(v[0])) : Vec3(float(v[0]), float(v[1]), float(v[2]));
            if (p.vector.x < 0.0f || p.vector.y < 0.0f || p.vector.z < 0.0f)
                fail(where, "<rgb> values must not be negative");
        } else if (tag == "spectrum") {
            checkAttributes(node, file, {"name", "value", "filename"});
            p = parseSpectrum(node, file);
        } else if (tag == "point" || tag == "vector") {
            checkAttributes(node, file, {"name", "value", "x", "y", "z"});
            p.kind = Property::Kind::Vector;
            p.vector =
                node.attribute("value") ? parseVec3(attribute(node, file, "value"), where) : xyz(node, file, 0.0f);
        } else if (tag == "transform") {
            checkAttributes(node, file, {"name"});
            p.kind = Property::Kind::Transform;
            p.matrix = parseTransform(node, file);
        } else {
            fail(where, "unknown element <" + tag + ">");
        }
        return p;
    }

    // x/y/z attributes, each defaulting to `fallback`.
    Vec3 xyz(const pugi::xml_node& node, const SourceFile& file, float fallback) const {
        Vec3 v(fallback);
        const char* names[3] = {"x", "y", "z"};
        for (int i = 0; i < 3; ++i)
            if (node.attribute(names[i])) v[i] = float(parseNumber(attribute(node, file, names[i]), at(node, file)));
        return v;
    }

    Property parseSpectrum(const pugi::xml_node& node, const SourceFile& file) {
        const Location where = at(node, file);
        Property p;
        std::vector<std::pair<double, double>> pairs;
        if (node.attribute("filename")) {
            // .spd: one "wavelength value" pair per line, '#' comments.
            Property name;
            name.string = attribute(node, file, "filename");
            name.where = where;
            const std::filesystem::path path = resolveFile(document_, name);
            std::istringstream in(readNamedFile(where, "spectrum file", path));
            for (std::string line; std::getline(in, line);) {
                const std::vector<std::string> tokens = splitList(line.substr(0, line.find('#')));
                if (tokens.empty()) continue;
                if (tokens.size() != 2)
                    fail({path.string(), 0}, "expected 'wavelength value' per line, got '" + line + "'");
                pairs.emplace_back(parseNumber(tokens[0], where), parseNumber(tokens[1], where));
            }
        } else {
            const std::string value = attribute(node, file, "value");
            const std::vector<std::string> tokens = splitList(value);
            if (tokens.size() == 1 && tokens[0].find(':') == std::string::npos) {
                p.kind = Property::Kind::Color;  // a constant spectrum is grey in RGB
                p.vector = Vec3(float(parseNumber(tokens[0], where)));
                if (p.vector.x < 0.0f) fail(where, "<spectrum> value must not be negative");
                return p;
            }
            for (const std::string& token : tokens) {
                const size_t colon = token.find(':');
                if (colon == std::string::npos) fail(where, "expected wavelength:value pairs, got '" + token + "'");
                pairs.emplace_back(parseNumber(token.substr(0, colon), where),
                                   parseNumber(token.substr(colon + 1), where));
            }
        }
        if (pairs.size() < 2) fail(where, "a <spectrum> list needs at least two wavelength:value pairs");
        for (size_t i = 0; i < pairs.size(); ++i) {
            if (i > 0 && !(pairs[i].first > pairs[i - 1].first)) fail(where, "<spectrum> wavelengths must increase");
            if (pairs[i].second < 0.0) fail(where, "<spectrum> values must not be negative");
            p.spectrum.push_back({float(pairs[i].first), float(pairs[i].second)});
        }
        p.kind = Property::Kind::Spectrum;
        return p;
    }

    // Operations compose in document order, each applied after (to the left of) the previous.
    Mat4 parseTransform(const pugi::xml_node& node, const SourceFile& file) const {
        Mat4 m(1.0f);
        for (const pugi::xml_node& op : node.children()) {
            if (op.type() != pugi::node_element) continue;
            const std::string tag = op.name();
            const Location where = at(op, file);
            Mat4 step(1.0f);
            if (tag == "translate") {
                checkAttributes(op, file, {"value", "x", "y", "z"});
                const Vec3 t =
                    op.attribute("value") ? parseVec3(attribute(op, file, "value"), where) : xyz(op, file, 0.0f);
                step[3] = Vec4(t, 1.0f);
            } else if (tag == "rotate") {
                checkAttributes(op, file, {"value", "axis", "x", "y", "z", "angle"});
                Vec3 axis = op.attribute("value")  ? parseVec3(attribute(op, file, "value"), where)
                            : op.attribute("axis") ? parseVec3(attribute(op, file, "axis"), where)
                                                   : xyz(op, file, 0.0f);
                if (glm::length(axis) == 0.0f) fail(where, "<rotate> needs a non-zero axis");
                const float angle = float(parseNumber(attribute(op, file, "angle"), where));
                step = Mat4(rotation(glm::normalize(axis), glm::radians(angle)));
            } else if (tag == "scale") {
                checkAttributes(op, file, {"value", "x", "y", "z"});
                Vec3 s = xyz(op, file, 1.0f);
                if (op.attribute("value")) {
                    const std::vector<double> v = parseNumbers(attribute(op, file, "value"), where);
                    if (v.size() != 1 && v.size() != 3) fail(where, "<scale> needs 1 or 3 numbers");
                    s = v.size() == 1 ? Vec3(float(v[0])) : Vec3(float(v[0]), float(v[1]), float(v[2]));
                }
                if (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f) fail(where, "<scale> must not be zero");
                step = glm::scale(Mat4(1.0f), s);
            } else if (tag == "matrix") {
                checkAttributes(op, file, {"value"});
                const std::vector<double> v = parseNumbers(attribute(op, file, "value"), where);
                const int n = v.size() == 16 ? 4 : v.size() == 9 ? 3 : 0;
                if (n == 0) fail(where, "<matrix> needs 16 (or 9) numbers, row-major");
                for (int r = 0; r < n; ++r)
                    for (int c = 0; c < n; ++c) step[c][r] = float(v[size_t(r * n + c)]);
                if (std::abs(glm::determinant(Mat3(step))) < 1e-12f) fail(where, "<matrix> is singular");
            } else if (tag == "lookat") {
                checkAttributes(op, file, {"origin", "target", "up"});
                const Vec3 up = op.attribute("up") ? parseVec3(attribute(op, file, "up"), where) : Vec3(0, 1, 0);
                step = lookAt(parseVec3(attribute(op, file, "origin"), where),
                              parseVec3(attribute(op, file, "target"), where), up, where);
            } else {
                fail(where,
                     "unknown transform operation <" + tag + "> (supported: translate, rotate, scale, matrix, lookat)");
            }
            m = step * m;
        }
        return m;
    }

    Document document_;
    std::map<std::string, std::string> parameters_;
    std::set<std::string> declared_;      // names of the <default>s and of the $names substituted:
    mutable std::set<std::string> used_;  // a define must name one of them
    std::map<std::string, std::shared_ptr<const Object>> objects_;  // by id
    std::vector<std::shared_ptr<Object>> created_;                  // every object, for resolveReferences
    std::vector<std::filesystem::path> includeStack_;
    int depth_ = 0;  // parseChildren calls in progress
};

}  // namespace

Document readMitsubaXml(const std::filesystem::path& path, const std::map<std::string, std::string>& defines) {
    return Parser(defines).run(path);
}

}  // namespace psdr::mitsuba
