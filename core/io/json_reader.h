// Typed access to JSON documents that reports every problem as "file: field.path: problem", for
// the scene format and the optimisation config.
#pragma once
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <nlohmann/json.hpp>
#include <psdr/core/math.h>

namespace psdr {

// A JSON document from a file or from text; errors name `source` (the file, or what the text is).
nlohmann::json parseJsonFile(const std::filesystem::path& path);
nlohmann::json parseJsonText(std::string_view text, const std::string& source);

class JsonReader {
public:
    JsonReader(const nlohmann::json& value, std::string file, std::string path)
        : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

    const nlohmann::json& json() const { return *value_; }
    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }

    bool has(const std::string& key) const { return value_->is_object() && value_->contains(key); }
    JsonReader operator[](const std::string& key) const;  // required member
    JsonReader operator[](size_t index) const;
    size_t size() const { return value_->size(); }

    bool isObject() const { return value_->is_object(); }
    bool isArray() const { return value_->is_array(); }
    bool isString() const { return value_->is_string(); }
    bool isNumber() const { return value_->is_number(); }

    void requireObject() const;
    void requireArray() const;
    // Fails on members not in `allowed` (catches typos such as "radience").
    void allowOnly(std::initializer_list<const char*> allowed) const;

    std::string string() const;
    double number() const;              // finite
    float single() const;               // finite as a float (|v| < 3.4e38)
    double positive() const;            // finite and > 0
    double nonNegative() const;         // finite and >= 0
    int integer(int lo, int hi) const;  // integral, in [lo, hi]
    bool boolean() const;
    Vec2 vec2() const;
    Vec3 vec3() const;
    Vec3 color() const;  // 3 non-negative numbers finite as floats (or one, replicated)

    [[noreturn]] void fail(const std::string& problem) const;

private:
    const nlohmann::json* value_;
    std::string file_, path_;
};

}  // namespace psdr
