// Mitsuba XML read into a tree of objects with typed, named properties: <include>, <default> and
// $name substitution, value elements (float, rgb, spectrum, transform, ...) and <ref id> are all
// resolved here, so the scene loader only maps Mitsuba objects onto ours. Every object and
// property keeps the file and line it came from, so each message can point at it.
#pragma once
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <psdr/core/io/mitsuba_spectrum.h>
#include <psdr/core/math.h>

namespace psdr::mitsuba {

struct Location {
    std::string file;
    int line = 0;
};

// Throws psdr::Error "file: line N: problem".
[[noreturn]] void fail(const Location& where, const std::string& problem);
// Prints "file:N: warning: problem" on stderr.
void warn(const Location& where, const std::string& problem);

struct Object;

struct Property {
    enum class Kind { Float, Integer, Boolean, String, Color, Spectrum, Vector, Transform, Object };
    Kind kind = Kind::Float;
    double number = 0.0;                   // Float, Integer
    bool boolean = false;                  // Boolean
    std::string string;                    // String
    Vec3 vector{0.0f};                     // Color (rgb, constant spectrum), Vector (point, vector)
    std::vector<SpectrumSample> spectrum;  // Spectrum: a wavelength:value list
    Mat4 matrix{1.0f};                     // Transform
    std::shared_ptr<const Object> object;  // Object: a named nested object or reference
    Location where;
    mutable bool used = false;
};

// <tag type="..." id="..."> with its named properties and unnamed nested objects (children;
// a <ref id> without a name is a child too). Queries mark properties used, so that whatever the
// loader never asked for can be reported by warnUnused().
struct Object {
    std::string tag, type, id;
    Location where;
    std::vector<std::pair<std::string, Property>> properties;  // unique names, document order
    std::vector<std::shared_ptr<const Object>> children;

    // "<bsdf type="diffuse">" for messages.
    std::string describe() const;

    const Property* find(const std::string& name) const;
    double number(const std::string& name, std::optional<double> fallback = {}) const;
    int integer(const std::string& name, std::optional<int> fallback = {}) const;
    bool boolean(const std::string& name, std::optional<bool> fallback = {}) const;
    std::string string(const std::string& name, std::optional<std::string> fallback = {}) const;
    Vec3 vector(const std::string& name, std::optional<Vec3> fallback = {}) const;  // point or vector
    Mat4 transform(const std::string& name) const;                                  // identity if absent

    // Nested objects with this tag, unnamed (children) or named (object properties): Mitsuba
    // treats a shape's <bsdf> and <ref name="bsdf" id="..."/> alike.
    std::vector<const Object*> nested(const std::string& tag) const;

    // Marks properties the loader accepts but has no use for (e.g. near_clip) as used.
    void ignore(std::initializer_list<const char*> names) const;
    // One warning per property nobody asked for.
    void warnUnused() const;
};

// Parses a scene file and everything it includes. The root object has tag "scene".
// Throws psdr::Error naming the file and line on malformed XML, unknown elements or attributes,
// bad numbers, undefined $parameters, unknown references, missing or recursive includes.
struct Document {
    std::shared_ptr<const Object> scene;
    std::filesystem::path directory;                 // the main file's directory
    std::vector<std::filesystem::path> searchPaths;  // each included file's directory and each <path value>
};
// `defines` (-D name=value) take the place of the <default> values of their names; a name the
// file neither declares by a <default> nor uses as $name is an error listing the defaults.
Document readMitsubaXml(const std::filesystem::path& path, const std::map<std::string, std::string>& defines = {});

// A file named by a property: tried relative to the main file's directory (Mitsuba's resolver
// root), then to the directory of the file the property is written in, then each search path in
// document order (so a wrapper that includes a scene from elsewhere still finds its meshes).
std::filesystem::path resolveFile(const Document& document, const Property& filename);

}  // namespace psdr::mitsuba
