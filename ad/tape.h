// The thread-local tape: a linear record of the active operations of one path contribution, each
// with at most two parents and their local partials, swept once backwards to get adjoints.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "ad/float_math.h"
#include "ad/gradient.h"
#include "ad/packet.h"
#include "ad/param.h"

namespace psdr::ad {

// V is the primal value type: float (scalar tape) or a float packet (one node holds W lanes).
// Node 0 is a sink: unary nodes and constant operands point their unused edge at it, so that the
// sweep has no branch on arity. Sizes are std::size_t so that the uint32/float stores of a node
// cannot alias them under type-based alias analysis.
template <class V> class Tape {
  public:
    static constexpr int W = lanes_v<V>;
    using Index = index_of<V>;

    PSDR_AD_INLINE static Tape& local() {
        static thread_local constinit Tape* current = nullptr;
        if (!current) [[unlikely]] current = make_local();
        return *current;
    }

    Tape() { reserve(1024, 64); }
    Tape(const Tape&) = delete;
    Tape& operator=(const Tape&) = delete;

    // Forget the previous path; capacity is kept, so recording allocates nothing after warm-up.
    void clear() {
        size_ = 1;
        leaves_ = 0;
    }
    // Recorded nodes (leaves included), excluding the sink.
    std::size_t size() const { return size_ - 1; }
    std::size_t leaf_count() const { return leaves_; }

    PSDR_AD_INLINE std::uint32_t push(std::uint32_t a, V da, std::uint32_t b, V db) {
        if (size_ == capacity_) [[unlikely]] grow_nodes();
        nodes_[size_] = {da, db, a, b};
        return std::uint32_t(size_++);
    }

    // A leaf node whose adjoint goes to the given parameter of each lane (kNoParam: none).
    PSDR_AD_INLINE std::uint32_t leaf(Index param) {
        if (leaves_ == leaf_capacity_) [[unlikely]] grow_leaves();
        std::uint32_t node = push(0, V{}, 0, V{});
        Leaf& l = leaf_[leaves_++];
        l.node = node;
        if constexpr (W == 1) l.param[0] = ParamIndex(param);
        else
            for (int k = 0; k < W; ++k) l.param[k] = ParamIndex(param[k]);
        return node;
    }

    // Reverse sweep from node `out` seeded with `seed`. A zero adjoint lane contributes exactly
    // zero (never 0 * inf), so untaken branches and masked-off lanes cannot poison the result.
    void backward(std::uint32_t out, V seed) {
        std::memset(static_cast<void*>(adj_.get()), 0, size_ * sizeof(V));
        if (out == 0) return;
        adj_[out] = seed;
        for (std::size_t i = out; i >= 1; --i) {
            const V a = adj_[i];
            const Node& p = nodes_[i];
            const Node& l = p;
            // Explicit fma in both variants: lane l of a packet rounds exactly like the scalar.
            if constexpr (W == 1) {
                if (a == 0.f) continue;
                adj_[l.a] = fma(p.da, a, adj_[l.a]);
                adj_[l.b] = fma(p.db, a, adj_[l.b]);
            } else {
                const auto live = a != 0.f;
                if (none(live)) continue;
                adj_[l.a] = fma(select(live, p.da, V{}), a, adj_[l.a]);
                adj_[l.b] = fma(select(live, p.db, V{}), a, adj_[l.b]);
            }
        }
    }

    // After backward: adjoint of a node (zero for node 0, i.e. constants).
    V adjoint(std::uint32_t node) const { return node ? adj_[node] : V{}; }

    // After backward: d(out)/d(param) summed over all reads of that parameter (per lane).
    V derivative(ParamIndex param) const {
        V d{};
        for (std::size_t k = 0; k < leaves_; ++k) {
            const Leaf& l = leaf_[k];
            if constexpr (W == 1) {
                if (l.param[0] == param) d += adj_[l.node];
            } else {
                for (int j = 0; j < W; ++j)
                    if (l.param[j] == param) d[j] += adj_[l.node][j];
            }
        }
        return d;
    }

    // After backward: add every leaf adjoint to its parameter. Lanes that read the same
    // parameter add up; zero adjoints (masked lanes) are skipped.
    void scatter(GradientBuffer& g) const {
        for (std::size_t k = 0; k < leaves_; ++k) {
            const Leaf& l = leaf_[k];
            for (int j = 0; j < W; ++j) {
                float a;
                if constexpr (W == 1) a = adj_[l.node];
                else a = adj_[l.node][j];
                if (a != 0.f && l.param[j] != kNoParam) g.add(l.param[j], double(a));
            }
        }
    }

  private:
    // One node: the partials towards its (at most) two parents. 16 bytes for scalars.
    struct Node {
        V da, db;
        std::uint32_t a, b;
    };
    struct Leaf {
        std::uint32_t node;
        ParamIndex param[W];
    };

    [[gnu::noinline]] static Tape* make_local() {
        static thread_local std::unique_ptr<Tape> owner = std::make_unique<Tape>();
        return owner.get();
    }

    void reserve(std::size_t nodes, std::size_t leaves) {
        nodes_ = std::make_unique_for_overwrite<Node[]>(nodes);
        adj_ = std::make_unique_for_overwrite<V[]>(nodes);
        leaf_ = std::make_unique_for_overwrite<Leaf[]>(leaves);
        capacity_ = nodes;
        leaf_capacity_ = leaves;
        nodes_[0] = {V{}, V{}, 0, 0};
        clear();
    }

    template <class E> static void regrow(std::unique_ptr<E[]>& p, std::size_t used, std::size_t n) {
        auto q = std::make_unique_for_overwrite<E[]>(n);
        std::copy(p.get(), p.get() + used, q.get());
        p = std::move(q);
    }

    [[gnu::noinline]] void grow_nodes() {
        const std::size_t n = capacity_ * 2;
        regrow(nodes_, size_, n);
        adj_ = std::make_unique_for_overwrite<V[]>(n);
        capacity_ = n;
    }
    [[gnu::noinline]] void grow_leaves() {
        regrow(leaf_, leaves_, leaf_capacity_ * 2);
        leaf_capacity_ *= 2;
    }

    std::unique_ptr<Node[]> nodes_;
    std::unique_ptr<V[]> adj_;
    std::unique_ptr<Leaf[]> leaf_;
    std::size_t size_ = 1, capacity_ = 0;
    std::size_t leaves_ = 0, leaf_capacity_ = 0;
};

}  // namespace psdr::ad
