// FNV-1a (64 bit) over bytes: the checksums --resume compares (inputs of a run, a checkpoint's
// own contents). It detects edits and accidental corruption; it is not a cryptographic hash.
#pragma once
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace psdr {

class ContentHash {
public:
    void bytes(const void* data, size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) state_ = (state_ ^ p[i]) * 0x100000001b3ull;
    }
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void value(const T& v) { bytes(&v, sizeof(T)); }
    // The count first, so that ["ab", "c"] and ["a", "bc"] differ.
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void values(std::span<const T> v) {
        value(v.size());
        bytes(v.data(), v.size_bytes());
    }
    template <class T>
    void values(const std::vector<T>& v) {
        values(std::span<const T>(v));
    }
    void text(std::string_view s) {
        value(s.size());
        bytes(s.data(), s.size());
    }

    uint64_t digest() const { return state_; }
    // 16 hex digits, as stored in checkpoints.
    std::string hex() const {
        char out[17];
        std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(state_));
        return out;
    }

private:
    uint64_t state_ = 0xcbf29ce484222325ull;
};

}  // namespace psdr
