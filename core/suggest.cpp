#include <psdr/core/suggest.h>

#include <algorithm>
#include <cctype>

namespace psdr {
namespace {

// Edit distance with insertions, deletions, substitutions and swaps of neighbours ("rsi" → "ris"
// is 1), case-insensitive.
size_t editDistance(const std::string& a, const std::string& b) {
    auto same = [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
    };
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
        for (size_t j = 1; j <= b.size(); ++j) {
            d[i][j] =
                std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
            if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

}  // namespace

std::string closestName(const std::string& given, const std::vector<std::string>& candidates) {
    const size_t allowed = std::max<size_t>(1, given.size() / 3);
    std::string best;
    size_t bestDistance = allowed + 1;
    for (const std::string& candidate : candidates) {
        const size_t d = editDistance(given, candidate);
        if (d < bestDistance) best = candidate, bestDistance = d;
    }
    return best;
}

std::string didYouMean(const std::string& given, const std::vector<std::string>& candidates) {
    const std::string best = closestName(given, candidates);
    return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

std::string nameList(const std::vector<std::string>& names, size_t limit) {
    std::string out;
    for (size_t i = 0; i < names.size() && i < limit; ++i) out += (i ? ", " : "") + names[i];
    if (names.size() > limit) out += ", … (" + std::to_string(names.size()) + " in all)";
    return out;
}

}  // namespace psdr
