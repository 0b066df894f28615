#include <psdr/core/io/json_reader.h>

#include <cmath>
#include <set>
#include <psdr/core/error.h>
#include <psdr/core/input_file.h>

namespace psdr {
namespace {

// A parser callback that refuses a key given twice in one object (nlohmann would keep the last,
// silently), naming it by its field path ("shapes[1].name").
class DuplicateKeyCheck {
public:
    explicit DuplicateKeyCheck(std::string file) : file_(std::move(file)) {}

    bool operator()(int, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        switch (event) {
            case Event::object_start:
                open_.push_back({true, {}, {}, 0});
                break;
            case Event::array_start:
                open_.push_back({false, {}, {}, 0});
                break;
            case Event::key: {
                Frame& frame = open_.back();
                frame.key = parsed.get<std::string>();
                if (!frame.keys.insert(frame.key).second)
                    fail(file_, path(), "key given twice in one object (JSON would keep only the last)");
                break;
            }
            case Event::object_end:
            case Event::array_end:
                open_.pop_back();
                elementDone();
                break;
            case Event::value:
                elementDone();
                break;
        }
        return true;
    }

private:
    struct Frame {
        bool object;
        std::set<std::string> keys;
        std::string key;  // objects: the member being read
        size_t index;     // arrays: the element being read
    };

    void elementDone() {
        if (!open_.empty() && !open_.back().object) ++open_.back().index;
    }
    std::string path() const {
        std::string out;
        for (const Frame& frame : open_)
            out += frame.object ? (out.empty() ? "" : ".") + frame.key : "[" + std::to_string(frame.index) + "]";
        return out;
    }

    std::string file_;
    std::vector<Frame> open_;
};

}  // namespace

nlohmann::json parseJsonFile(const std::filesystem::path& path) {
    return parseJsonText(readInputFile(path), path.string());
}

nlohmann::json parseJsonText(std::string_view text, const std::string& source) {
    try {
        return nlohmann::json::parse(text, DuplicateKeyCheck(source));
    } catch (const nlohmann::json::exception& e) {
        // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ...";
        // keep what follows the bracketed id.
        const std::string what = e.what();
        const size_t at = what.find("] ");
        psdr::fail(source, "", "malformed JSON: " + (at == std::string::npos ? what : what.substr(at + 2)));
    }
}

void JsonReader::fail(const std::string& problem) const { psdr::fail(file_, path_, problem); }

JsonReader JsonReader::operator[](const std::string& key) const {
    requireObject();
    if (!value_->contains(key)) psdr::fail(file_, path_.empty() ? key : path_ + "." + key, "missing field");
    return JsonReader(value_->at(key), file_, path_.empty() ? key : path_ + "." + key);
}

JsonReader JsonReader::operator[](size_t index) const {
    requireArray();
    if (index >= value_->size()) fail("index " + std::to_string(index) + " out of range");
    return JsonReader(value_->at(index), file_, path_ + "[" + std::to_string(index) + "]");
}

void JsonReader::requireObject() const {
    if (!value_->is_object()) fail("expected an object");
}

void JsonReader::requireArray() const {
    if (!value_->is_array()) fail("expected an array");
}

void JsonReader::allowOnly(std::initializer_list<const char*> allowed) const {
    requireObject();
    for (const auto& item : value_->items()) {
        bool known = false;
        for (const char* a : allowed) known = known || item.key() == a;
        if (!known) psdr::fail(file_, path_.empty() ? item.key() : path_ + "." + item.key(), "unknown field");
    }
}

std::string JsonReader::string() const {
    if (!value_->is_string()) fail("expected a string");
    return value_->get<std::string>();
}

double JsonReader::number() const {
    if (!value_->is_number()) fail("expected a number");
    const double v = value_->get<double>();
    if (!std::isfinite(v)) fail("number is not finite");
    return v;
}

float JsonReader::single() const {
    const double v = number();
    if (!std::isfinite(float(v))) fail("number is out of the float range (got " + value_->dump() + ")");
    return float(v);
}

double JsonReader::positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be positive (got " + value_->dump() + ")");
    return v;
}

double JsonReader::nonNegative() const {
    const double v = number();
    if (v < 0.0) fail("must not be negative (got " + value_->dump() + ")");
    return v;
}

int JsonReader::integer(int lo, int hi) const {
    const double v = number();
    if (v != std::floor(v)) fail("expected an integer (got " + value_->dump() + ")");
    if (v < lo || v > hi)
        fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + value_->dump() + ")");
    return int(v);
}

bool JsonReader::boolean() const {
    if (!value_->is_boolean()) fail("expected true or false");
    return value_->get<bool>();
}

Vec2 JsonReader::vec2() const {
    if (!value_->is_array() || value_->size() != 2) fail("expected an array of 2 numbers");
    return Vec2((*this)[0].single(), (*this)[1].single());
}

Vec3 JsonReader::vec3() const {
    if (!value_->is_array() || value_->size() != 3) fail("expected an array of 3 numbers");
    return Vec3((*this)[0].single(), (*this)[1].single(), (*this)[2].single());
}

Vec3 JsonReader::color() const {
    if (!value_->is_number() && (!value_->is_array() || value_->size() != 3))
        fail("expected an RGB array of 3 numbers");
    auto channel = [](const JsonReader& c) {
        c.nonNegative();
        return c.single();
    };
    if (value_->is_number()) return Vec3(channel(*this));
    return Vec3(channel((*this)[0]), channel((*this)[1]), channel((*this)[2]));
}

}  // namespace psdr
