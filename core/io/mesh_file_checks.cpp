// What OpenMesh's mesh readers get wrong: each check runs before OpenMesh sees the file and
// turns an input it would crash, hang, run out of memory or quietly misread on into one clear error.
#include <psdr/core/io/mesh_file_checks.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <psdr/core/error.h>
#include <psdr/core/input_file.h>

namespace psdr {
namespace {

// The whole token as a base-10 integer (optional '-'), or nothing.
std::optional<long long> parseInteger(const std::string& token) {
    long long value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
    return value;
}

// A decimal number, as OpenMesh's readers (std::istream >>) parse one, whose float is finite:
// strtof alone would also take hex floats, which the stream reads as 0 followed by garbage.
bool isFiniteNumber(const std::string& token) {
    if (token.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
    char* end = nullptr;
    const float value = std::strtof(token.c_str(), &end);
    return end != token.c_str() && *end == '\0' && std::isfinite(value);
}

}  // namespace

// OBJ: OpenMesh's reader asserts (aborts the process) on a face line none of whose corners
// parses, e.g. "f /5/2"; silently skips a `v` or `vn` line whose numbers do not parse (nan and inf
// included), shifting every later vertex or normal index; gives a face no texture coordinates when one of its vt indices is out of
// range or missing; and reads any file an `mtllib` line names, /dev/zero included, to its end.
// So every corner is v, v/vt, v//vn or v/vt/vn with int indices inside the file, a face has vt
// (vn) on all corners or none, v/vt/vn lines hold finite numbers, and mtllib names no device.
void checkObjFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path);
    std::string line;
    // Per kind (v, vt, vn): lines so far, and the largest positive index a face uses.
    long long count[3] = {0, 0, 0}, largest[3] = {0, 0, 0};
    size_t largestLine[3] = {0, 0, 0};
    static const char* const kKinds[3] = {"vertex", "texture coordinate", "normal"};
    for (size_t number = 1; std::getline(in, line); ++number) {
        const std::string where = "line " + std::to_string(number);
        std::istringstream words(line);
        std::string keyword;
        if (!(words >> keyword)) continue;
        const std::vector<std::string> rest{std::istream_iterator<std::string>(words),
                                            std::istream_iterator<std::string>()};
        auto numbers = [&](size_t n) {
            return rest.size() >= n && std::all_of(rest.begin(), rest.begin() + std::ptrdiff_t(n), isFiniteNumber);
        };
        if (keyword == "v" || keyword == "vt" || keyword == "vn") {
            const int kind = keyword == "v" ? 0 : keyword == "vt" ? 1 : 2;
            if (!numbers(kind == 1 ? 2 : 3))
                fail(file, where,
                     std::string("a ") + kKinds[kind] + " needs " + (kind == 1 ? "2" : "3") + " finite numbers");
            ++count[kind];
        } else if (keyword == "mtllib") {
            // The rest of the line, trimmed, after the OBJ's directory, as OpenMesh joins them.
            const size_t first = line.find_first_not_of(" \t\r", line.find("mtllib") + 6);
            const size_t last = line.find_last_not_of(" \t\r");
            // OpenMesh reads what it names to its end: a device or pipe never ends (a missing
            // library is only warned about, a directory reads as empty).
            if (first != std::string::npos) {
                const std::string directory = path.has_parent_path() ? path.parent_path().string() + "/" : "./";
                const std::filesystem::path library = directory + line.substr(first, last + 1 - first);
                std::error_code ec;
                const auto status = std::filesystem::status(library, ec);
                if (std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
                    try {
                        checkInputFile(library);
                    } catch (const Error& e) {
                        fail(file, where, std::string("mtllib names ") + e.what());
                    }
                }
            }
        } else if (keyword == "f") {
            if (rest.size() < 3) fail(file, where, "a face needs at least 3 corners");
            int firstPattern = 0;  // which of vt, vn the first corner has (bits 1, 2)
            for (size_t c = 0; c < rest.size(); ++c) {
                const std::string& corner = rest[c];
                const auto bad = [&](const std::string& problem) {
                    fail(file, where, "face corner '" + corner + "': " + problem);
                };
                int pattern = 0;
                size_t start = 0;
                for (int part = 0; part < 3 && start != std::string::npos; ++part) {  // OpenMesh ignores a 4th
                    const size_t end = corner.find('/', start);
                    const std::string index =
                        corner.substr(start, end == std::string::npos ? std::string::npos : end - start);
                    start = end == std::string::npos ? end : end + 1;
                    if (index.empty() && part > 0) continue;  // v//vn, v/
                    const std::optional<long long> i = parseInteger(index);
                    if (!i || *i == 0 || *i < INT32_MIN || *i > INT32_MAX)
                        bad("expected v, v/vt, v//vn or v/vt/vn with non-zero integer indices");
                    if (*i < 0 && -*i > count[part])
                        bad("refers to " + std::string(kKinds[part]) + " " + std::to_string(*i) + " with " +
                            std::to_string(count[part]) + " before it");
                    if (*i > largest[part]) largest[part] = *i, largestLine[part] = number;
                    pattern |= 1 << part;
                }
                if (c == 0) firstPattern = pattern;
                else if (pattern != firstPattern)
                    bad("texture coordinates or normals on some corners of the face only");
            }
        }
    }
    for (int kind = 0; kind < 3; ++kind)
        if (largest[kind] > count[kind])
            fail(file, "line " + std::to_string(largestLine[kind]),
                 "a face refers to " + std::string(kKinds[kind]) + " " + std::to_string(largest[kind]) + " of " +
                     std::to_string(count[kind]));
}

// OFF, as Debian's OpenMesh 9.0 reads it: the whole first line is the header and only its magic
// is used (counts after it are ignored and read from what follows); the rest is a stream of words
// with no comments, numbers going into uninitialised unsigned ints (a count it fails to read is
// garbage: "OFF 0 0" allocated 2 GiB); a vertex is its 3 coordinates (6 with N) followed by the
// rest of its line, a face its corner count and that many indices, followed by the rest of its line
// only with C (without, anything after the indices is the next face's count). So a file must read
// the same as words and as lines: the counts alone on the second line, one vertex and one face per
// line, every vertex and face announced present, and every number what OpenMesh will read.
void checkOffFile(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::string line;
    size_t number = 0;
    std::vector<std::string> words;
    auto bad = [&](const std::string& problem) { fail(path.string(), "line " + std::to_string(number), problem); };
    auto nextLine = [&] {  // the next line that holds words (OpenMesh's stream skips blank ones)
        while (std::getline(in, line)) {
            ++number;
            std::istringstream split(line);
            words.assign(std::istream_iterator<std::string>(split), std::istream_iterator<std::string>());
            if (!words.empty()) return true;
        }
        return false;
    };
    // The word as a count or index below `below`: digits only, as an unsigned int reads them.
    auto unsignedBelow = [](const std::string& word, long long below) -> std::optional<long long> {
        const std::optional<long long> value =
            word.find_first_not_of("0123456789") == std::string::npos ? parseInteger(word) : std::nullopt;
        return value && *value < below ? value : std::nullopt;
    };
    if (!std::getline(in, line)) return;  // OpenMesh rejects an empty file itself
    number = 1;
    std::istringstream headerWords(line);
    std::string magic, extra;
    headerWords >> magic;
    if (magic.find("OFF") == std::string::npos) return;  // not OFF: OpenMesh rejects it itself
    static const std::regex kHeader("(ST)?C?N?OFF");
    if (!std::regex_match(magic, kHeader))
        bad("unsupported OFF header '" + magic + "' (OFF, COFF, NOFF, CNOFF, STOFF, ...)");
    if (headerWords >> extra) {
        if (extra == "BINARY") bad("binary OFF files are not supported");
        bad("the counts go on the line after '" + magic + "' (OpenMesh ignores the rest of the header line)");
    }
    const bool normals = magic.find('N') != std::string::npos, uvs = magic.starts_with("ST");
    const bool colours = magic.find('C') != std::string::npos;
    // OpenMesh reads a vertex's uvs after its colour, as far as it can tell the colour's items apart.
    if (uvs && colours) bad("texture coordinates with colours ('" + magic + "') are not supported");
    if (!nextLine() || words.size() != 3 || !std::all_of(words.begin(), words.end(), [&](const std::string& w) {
            return unsignedBelow(w, 1ll << 32).has_value();
        }))
        bad("expected a line of three non-negative integers: the vertex, face and edge counts");
    const long long vertices = *parseInteger(words[0]), faces = *parseInteger(words[1]);
    if (faces == 0) bad("the mesh has no faces");
    if (vertices < 3) bad("a mesh with faces needs at least 3 vertices");
    const size_t needed = (normals ? 6 : 3) + (uvs ? 2 : 0);
    for (long long v = 0; v < vertices; ++v) {
        if (!nextLine()) bad("the file ends before its " + std::to_string(vertices) + " vertices");
        if (words.size() < needed ||
            !std::all_of(words.begin(), words.begin() + std::ptrdiff_t(needed), isFiniteNumber))
            bad("a vertex needs " + std::to_string(needed) + " finite numbers (" +
                (normals ? "position, normal" : "position") + (uvs ? ", texture coordinates" : "") + ")");
    }
    // OpenMesh keeps adding faces after the end of the file until it has the announced count (a
    // header of 777777774 faces took minutes): the file must hold every face it announces.
    for (long long f = 0; f < faces; ++f) {
        if (!nextLine()) bad("the file ends before its " + std::to_string(faces) + " faces");
        const std::optional<long long> count = unsignedBelow(words[0], vertices + 1);
        if (!count || *count < 3) bad("a face needs 3 to " + std::to_string(vertices) + " corners");
        const size_t corners = size_t(*count);
        if (words.size() < corners + 1) bad("a face lists fewer indices than its corner count");
        if (words.size() > corners + 1 && !colours)
            bad("values after a face's " + std::to_string(corners) + " indices (a face colour needs a COFF header)");
        for (size_t c = 1; c <= corners; ++c)
            if (!unsignedBelow(words[c], vertices))
                bad("face index '" + words[c] + "' is not a vertex (0 to " + std::to_string(vertices - 1) + ")");
    }
}

// PLY, as Debian's OpenMesh 9.0 reads it. It never returns from a header without end_header; it
// reads the header as a stream of words, not lines, and once a read fails it repeats the last
// keyword forever (adding an element each time, until memory runs out); it trusts every list
// count; it reads a list property other than a face's vertex_indices or texcoord as one scalar;
// it places a binary body 12 bytes (14 with CRLF) after the last header word before end_header;
// and it turns unparsable or non-finite ASCII numbers into arbitrary finite ones. So the header
// must read the same as words and as lines, and the body must hold what the header announces.
namespace {

struct PlyType {
    int size;
    bool integer, isSigned;
};
const std::map<std::string, PlyType>& plyTypes() {
    static const std::map<std::string, PlyType> types = {
        {"char", {1, true, true}},    {"int8", {1, true, true}},     {"uchar", {1, true, false}},
        {"uint8", {1, true, false}},  {"short", {2, true, true}},    {"int16", {2, true, true}},
        {"ushort", {2, true, false}}, {"uint16", {2, true, false}},  {"int", {4, true, true}},
        {"int32", {4, true, true}},   {"uint", {4, true, false}},    {"uint32", {4, true, false}},
        {"float", {4, false, true}},  {"float32", {4, false, true}}, {"double", {8, false, true}},
        {"float64", {8, false, true}}};
    return types;
}

struct PlyProperty {
    std::string name;
    PlyType type;                      // of the items, for a list
    std::optional<PlyType> countType;  // set for a list
};

struct PlyElement {
    std::string name;
    size_t count;
    std::vector<PlyProperty> properties;
};

struct PlyHeader {
    bool ascii = true, bigEndian = false;
    std::vector<PlyElement> elements;
    std::streamoff bodyStart = 0;
};

bool isIndexList(const std::string& name) { return name == "vertex_indices" || name == "vertex_index"; }

// What OpenMesh would misread in this property, or nothing. Its readers convert by the property's
// role, not its type: a binary value of a type the role does not expect is not read at all (the
// rest of the body shifts), and ASCII colours, texture numbers and indices are read as integers.
std::string plyPropertyProblem(const PlyElement& element, const PlyProperty& property, bool ascii) {
    static const std::set<std::string> vertexFloats = {"x", "y", "z", "nx", "ny", "nz", "u", "v", "s", "t"};
    static const std::set<std::string> colours = {"red",         "green",         "blue",        "alpha",
                                                  "diffuse_red", "diffuse_green", "diffuse_blue"};
    const bool face = element.name == "face", vertex = element.name == "vertex";
    if (property.countType) {
        if (!property.countType->integer) return "the count type of a list must be an integer type";
        if (!face || (!isIndexList(property.name) && property.name != "texcoord"))
            return "OpenMesh reads no list but a face's vertex_indices and texcoord";
        if (isIndexList(property.name) && !property.type.integer) return "vertex indices must have an integer type";
        if (property.name == "texcoord" && !ascii && property.type.integer)
            return "binary texcoord values must have a float type";
    }
    // OpenMesh drops every face property declared before the vertex indices.
    if (face && element.properties.empty() && !isIndexList(property.name))
        return "a face's first property must be its vertex_indices";
    if (vertex && !ascii && vertexFloats.count(property.name) && property.type.integer)
        return "binary vertex coordinates, normals and texture coordinates must have a float type";
    if ((vertex || face) && colours.count(property.name) && property.type.size == 8)
        return "colours must not be double";
    if (face && property.name == "texnumber" && !property.type.integer) return "texnumber must have an integer type";
    return "";
}

bool isPlyKeyword(const std::string& word) {
    return word == "element" || word == "property" || word == "comment" || word == "end_header";
}

PlyHeader readPlyHeader(const std::string& file, std::istream& in) {
    std::string raw, line;
    std::streamoff lineStart = 0;
    auto nextLine = [&] {
        lineStart = in.tellg();
        if (!std::getline(in, raw)) return false;
        line = raw;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
    };
    if (!nextLine() || line != "ply") fail(file, "", "not a PLY file (the first line is not 'ply')");
    auto bad = [&](const std::string& problem) { fail(file, "header line '" + line + "'", problem); };
    PlyHeader header;
    std::set<std::string> names;
    std::streamoff lastWordEnd = 3;  // where OpenMesh's stream stands after the header's last word so far
    bool second = true;              // the line after 'ply' (blank lines are no words to OpenMesh)
    while (true) {
        if (!nextLine()) fail(file, "", "PLY header has no end_header line");
        std::istringstream stream(line);
        const std::vector<std::string> words{std::istream_iterator<std::string>(stream),
                                             std::istream_iterator<std::string>()};
        if (words.empty()) continue;
        const std::string& keyword = words[0];
        const size_t n = words.size();
        // OpenMesh takes the second line's first three words as the format, whatever they are.
        if (second != (keyword == "format")) bad("the format line must be the second line, and the only one");
        if (keyword == "format") {
            if (n != 3 || words[2] != "1.0" ||
                (words[1] != "ascii" && words[1] != "binary_little_endian" && words[1] != "binary_big_endian"))
                bad("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            header.ascii = words[1] == "ascii";
            header.bigEndian = words[1] == "binary_big_endian";
        } else if (keyword == "element") {
            // OpenMesh reads the count as an unsigned int.
            const std::optional<long long> count = n == 3 && words[2][0] != '-' ? parseInteger(words[2]) : std::nullopt;
            if (!count) bad("expected 'element NAME COUNT'");
            if (*count > std::numeric_limits<unsigned>::max())
                bad("element count beyond " + std::to_string(std::numeric_limits<unsigned>::max()));
            if (!names.insert(words[1]).second) bad("a second element '" + words[1] + "'");
            header.elements.push_back({words[1], size_t(*count), {}});
        } else if (keyword == "property") {
            if (header.elements.empty()) bad("property before any element");  // OpenMesh crashes on it
            const auto& types = plyTypes();
            const bool list = n > 1 && words[1] == "list";
            if (!(list ? n == 5 && types.count(words[2]) && types.count(words[3]) : n == 3 && types.count(words[1])))
                bad("expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
            PlyElement& element = header.elements.back();
            const PlyProperty property = list ? PlyProperty{words[4], types.at(words[3]), types.at(words[2])}
                                              : PlyProperty{words[2], types.at(words[1]), std::nullopt};
            const std::string problem = plyPropertyProblem(element, property, header.ascii);
            if (!problem.empty()) bad(problem);
            element.properties.push_back(property);
        } else if (keyword == "obj_info") {
            // Its words are keywords to OpenMesh: 'obj_info element x' starts an element.
            for (size_t k = 1; k < n; ++k)
                if (isPlyKeyword(words[k])) bad("PLY keyword '" + words[k] + "' inside an obj_info line");
        } else if (keyword == "end_header") {
            if (n != 1) bad("expected 'end_header' alone on its line");
            // OpenMesh loops over the items of an element even when they hold nothing.
            for (const PlyElement& element : header.elements)
                if (element.count > 0 && element.properties.empty())
                    fail(file, "element '" + element.name + "'",
                         std::to_string(element.count) + " items but no properties");
            header.bodyStart = lineStart + std::streamoff(raw.size()) + (in.eof() ? 0 : 1);
            if (!header.ascii) {
                const std::streamoff gap = header.bodyStart - lastWordEnd;
                std::string between(size_t(std::clamp<std::streamoff>(gap, 0, 14)), '\0');
                in.clear();
                in.seekg(lastWordEnd);
                in.read(between.data(), std::streamsize(between.size()));
                if (gap > 14 || (between != "\nend_header\n" && between != "\r\nend_header\r\n"))
                    bad("OpenMesh starts a binary body 12 bytes after the last header word: 'end_header' must be "
                        "the next line, with no comment, blank line or trailing space before it");
                in.seekg(header.bodyStart);
            }
            return header;
        } else if (keyword != "comment") {
            bad("unknown PLY header keyword '" + keyword + "'");
        }
        // OpenMesh reads the rest of a comment line with the line's newline; other lines word by word.
        lastWordEnd =
            lineStart + std::streamoff(keyword == "comment" ? raw.size() + 1 : raw.find_last_not_of(" \t\r\v\f") + 1);
        second = false;
    }
}

bool fitsPlyInteger(long long value, const PlyType& type) {
    const int bits = 8 * type.size;
    return type.isSigned ? value >= -(1LL << (bits - 1)) && value < (1LL << (bits - 1))
                         : value >= 0 && value < (1LL << bits);
}

// One element per line, each property's values in order: a list as a count n and n values.
void checkPlyAsciiBody(const std::string& file, std::istream& in, const PlyHeader& header) {
    size_t e = 0, record = 0;
    auto skipFinished = [&] {
        while (e < header.elements.size() && record == header.elements[e].count) ++e, record = 0;
    };
    std::string line;
    for (skipFinished(); e < header.elements.size() && std::getline(in, line); skipFinished()) {
        std::istringstream stream(line);
        const std::vector<std::string> tokens{std::istream_iterator<std::string>(stream),
                                              std::istream_iterator<std::string>()};
        if (tokens.empty()) continue;
        const PlyElement& element = header.elements[e];
        const std::string where = element.name + " " + std::to_string(record);
        size_t t = 0;
        auto value = [&](const PlyType& type) {
            if (t == tokens.size()) return false;
            const std::string& token = tokens[t++];
            if (!type.integer) return isFiniteNumber(token);
            const std::optional<long long> v = parseInteger(token);
            return v && fitsPlyInteger(*v, type);
        };
        for (const PlyProperty& property : element.properties) {
            const std::string what = "property '" + property.name + "': ";
            if (!property.countType) {
                if (!value(property.type))
                    fail(file, where,
                         what + (property.type.integer ? "missing or not an integer of its type"
                                                       : "missing, not a number or not finite"));
                continue;
            }
            const std::optional<long long> count = t < tokens.size() ? parseInteger(tokens[t++]) : std::nullopt;
            // Fewer than 3 is no face, and none makes OpenMesh assert on a texcoord that follows.
            if (count && isIndexList(property.name) && *count < 3)
                fail(file, where, "a face needs at least 3 vertices");
            bool ok = count && fitsPlyInteger(*count, *property.countType) && *count <= (long long)(tokens.size() - t);
            for (long long k = 0; ok && k < *count; ++k) ok = value(property.type);
            if (!ok)
                fail(file, where,
                     what + "expected a count n and n " + (property.type.integer ? "integers" : "finite numbers"));
        }
        if (t != tokens.size()) fail(file, where, "more values than the element has properties");
        ++record;
    }
    if (e < header.elements.size())
        fail(file, "",
             "file ends early: element '" + header.elements[e].name + "' has " + std::to_string(record) + " of " +
                 std::to_string(header.elements[e].count) + " lines");
}

// Every list count non-negative and every value inside the file.
void checkPlyBinaryBody(const std::string& file, std::istream& in, const PlyHeader& header) {
    in.seekg(0, std::ios::end);
    uint64_t left = uint64_t(in.tellg() - header.bodyStart);
    in.seekg(header.bodyStart);
    // Skips the next bytes, or reads them into `into`.
    auto consume = [&](uint64_t bytes, const std::string& where, char* into = nullptr) {
        if (bytes > left)
            fail(file, where,
                 "the file ends early (" + std::to_string(left) + " bytes left, " + std::to_string(bytes) + " needed)");
        left -= bytes;
        if (into) in.read(into, std::streamsize(bytes));
        else
            in.ignore(std::streamsize(bytes));
    };
    for (const PlyElement& element : header.elements) {
        const bool anyList = std::any_of(element.properties.begin(), element.properties.end(),
                                         [](const PlyProperty& p) { return p.countType.has_value(); });
        if (!anyList) {
            uint64_t recordSize = 0;
            for (const PlyProperty& property : element.properties) recordSize += property.type.size;
            consume(recordSize * element.count, "element '" + element.name + "'");
            continue;
        }
        for (size_t record = 0; record < element.count; ++record)
            for (const PlyProperty& property : element.properties) {
                const std::string where = element.name + " " + std::to_string(record);
                if (!property.countType) {
                    consume(property.type.size, where);
                    continue;
                }
                const PlyType& countType = *property.countType;
                unsigned char bytes[4] = {};
                consume(countType.size, where, reinterpret_cast<char*>(bytes));
                uint64_t u = 0;
                for (int k = 0; k < countType.size; ++k)
                    u |= uint64_t(bytes[header.bigEndian ? countType.size - 1 - k : k]) << (8 * k);
                const int bits = 8 * countType.size;
                const bool negative = countType.isSigned && (u >> (bits - 1)) != 0;
                if (negative) fail(file, where, "property '" + property.name + "': negative list count");
                if (isIndexList(property.name) && u < 3) fail(file, where, "a face needs at least 3 vertices");
                consume(u * uint64_t(property.type.size), where + ", property '" + property.name + "'");
            }
    }
}

}  // namespace

void checkPlyFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path, std::ios::binary);
    const PlyHeader header = readPlyHeader(file, in);
    if (header.ascii) checkPlyAsciiBody(file, in, header);
    else
        checkPlyBinaryBody(file, in, header);
}

// STL: OpenMesh's reader turns unparsable or non-finite numbers into arbitrary finite ones, and
// merges NaN vertices into others. Binary or ASCII is told apart by the size, as OpenMesh does. An
// ASCII file it reads by lines: any line containing "outer" (or "OUTER") starts a facet, "solid
// outerwall" included, and the next three lines are its vertices whatever their first word; other
// lines are skipped. So those three lines must each be a word and three finite numbers.
void checkStlFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    char header[84];
    if (size >= 84 && in.read(header, 84)) {
        uint32_t facets;
        std::memcpy(&facets, header + 80, 4);
        if (size == 84 + 50 * uintmax_t(facets)) {
            float facet[12];
            for (uint32_t f = 0; f < facets && in.read(reinterpret_cast<char*>(facet), 48) && in.ignore(2); ++f)
                for (int k = 3; k < 12; ++k)  // the three vertices after the facet normal
                    if (!std::isfinite(facet[k]))
                        fail(file, "facet " + std::to_string(f), "vertex coordinate is not finite");
            return;
        }
    }
    in.clear();
    in.seekg(0);
    std::string line;
    for (size_t number = 1; std::getline(in, line); ++number) {
        if (line.find("outer") == std::string::npos && line.find("OUTER") == std::string::npos) continue;
        const size_t start = number;
        for (int corner = 0; corner < 3; ++corner) {
            const bool read = bool(std::getline(in, line));
            ++number;
            std::istringstream words(line);
            std::string word, x, y, z;
            if (!read || !(words >> word >> x >> y >> z) || !isFiniteNumber(x) || !isFiniteNumber(y) ||
                !isFiniteNumber(z))
                fail(file, "line " + std::to_string(number),
                     "expected 'vertex x y z' with finite numbers: the facet begun on line " + std::to_string(start) +
                         " (a line containing 'outer') needs three vertex lines after it");
        }
    }
}

}  // namespace psdr
