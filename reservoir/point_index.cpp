#include <psdr/reservoir/point_index.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace psdr {

// A balanced k-d tree: each inner node splits its points at the median of their widest axis; a
// leaf holds at most kLeaf points. Nodes are in depth-first order (an inner node's first child
// follows it) and the points in leaf order, so a search reads memory mostly forwards.
struct PointIndex::Tree {
    static constexpr uint32_t kLeaf = 8;
    static constexpr uint32_t kLeafAxis = 3;
    struct Node {
        uint32_t axis;         // 0-2 for an inner node, kLeafAxis for a leaf
        float split;           // inner: points of the first child have coordinate ≤ split, the second ≥
        uint32_t first, last;  // inner: (unused, second child); leaf: its points [first, last)
    };
    std::vector<Node> nodes;
    std::vector<Vec3> points;        // in leaf order
    std::vector<uint32_t> original;  // leaf order -> index given to the constructor

    explicit Tree(const std::vector<Vec3>& given) : original(given.size()) {
        std::iota(original.begin(), original.end(), 0u);
        nodes.reserve(2 * given.size() / kLeaf + 1);
        build(given, 0, uint32_t(given.size()));
        points.resize(given.size());
        for (size_t j = 0; j < given.size(); ++j) points[j] = given[original[j]];
    }

    void build(const std::vector<Vec3>& given, uint32_t first, uint32_t last) {
        const size_t node = nodes.size();
        nodes.push_back({kLeafAxis, 0.0f, first, last});
        if (last - first <= kLeaf) return;
        Vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
        for (uint32_t i = first; i < last; ++i)
            lo = glm::min(lo, given[original[i]]), hi = glm::max(hi, given[original[i]]);
        const Vec3 extent = hi - lo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
        const uint32_t middle = first + (last - first) / 2;
        std::nth_element(original.begin() + first, original.begin() + middle, original.begin() + last,
                         [&](uint32_t a, uint32_t b) {
                             const float ka = given[a][axis], kb = given[b][axis];
                             return ka < kb || (ka == kb && a < b);
                         });
        const float split = given[original[middle]][axis];
        build(given, first, middle);
        const uint32_t second = uint32_t(nodes.size());
        build(given, middle, last);
        nodes[node] = {uint32_t(axis), split, 0, second};
    }

    // The k nearest points found so far within the bound, closest first, ties by original index.
    struct Nearest {
        int k, count = 0;
        float bound;  // just above radius²: a point at exactly the radius is kept
        uint32_t* indices;
        float* distances;
        float worst() const { return count == k ? distances[k - 1] : bound; }
        void offer(float d, uint32_t index) {
            const bool full = count == k;
            if (!(d < worst() || (full && d == distances[k - 1] && index < indices[k - 1]))) return;
            int j = full ? k - 1 : count++;
            for (; j > 0 && (distances[j - 1] > d || (distances[j - 1] == d && indices[j - 1] > index)); --j)
                distances[j] = distances[j - 1], indices[j] = indices[j - 1];
            distances[j] = d, indices[j] = index;
        }
    };

    // Depth first, nearer child first; `offset` holds the squared distance from the query to the
    // node's cell along each axis, `cell` their sum (a lower bound on any of its points' distance).
    void search(uint32_t n, const Vec3& query, Vec3& offset, float cell, Nearest& found) const {
        const Node& node = nodes[n];
        if (node.axis == kLeafAxis) {
            for (uint32_t i = node.first; i < node.last; ++i) {
                const Vec3 d = query - points[i];
                found.offer(d.x * d.x + d.y * d.y + d.z * d.z, original[i]);
            }
            return;
        }
        const float diff = query[int(node.axis)] - node.split;
        const uint32_t nearer = diff < 0.0f ? n + 1 : node.last, farther = diff < 0.0f ? node.last : n + 1;
        search(nearer, query, offset, cell, found);
        const float before = offset[int(node.axis)];
        const float farCell = cell - before + diff * diff;
        if (farCell > found.worst()) return;
        offset[int(node.axis)] = diff * diff;
        search(farther, query, offset, farCell, found);
        offset[int(node.axis)] = before;
    }
};

PointIndex::PointIndex() = default;
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

PointIndex::PointIndex(std::vector<Vec3> points) {
    if (!points.empty()) tree_ = std::make_unique<Tree>(points);
}

int PointIndex::nearest(const Vec3& query, int k, float radius, std::span<uint32_t> out) const {
    if (!tree_ || k <= 0) return 0;
    constexpr int kMaxCandidates = 64;
    k = std::min({k, kMaxCandidates, int(out.size())});
    float distances[kMaxCandidates];
    Tree::Nearest found{.k = k,
                        .bound = std::nextafter(radius * radius, std::numeric_limits<float>::infinity()),
                        .indices = out.data(),
                        .distances = distances};
    Vec3 offset(0.0f);
    tree_->search(0, query, offset, 0.0f, found);
    return found.count;
}

}  // namespace psdr
