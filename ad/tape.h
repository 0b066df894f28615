// The thread-local tape: a linear record of the active operations of one path contribution as
// a flat list of weighted edges (local partials), swept once backwards to get adjoints.
#pragma once

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <immintrin.h>

#include <psdr/ad/float_math.h>
#include <psdr/ad/gradient.h>
#include <psdr/ad/packet.h>
#include <psdr/ad/param.h>

namespace psdr::ad {

// V is the primal value type: float (scalar tape) or a float packet (one edge holds W lanes).
//
// Ids: an operation node is a positive id 1, 2, ... in recording order, a parameter leaf a
// negative id -1, -2, ...; 0 is "constant". A Var's `node` holds its id as a handle, shifted
// into link position (see handle()).
// Nodes have any number of parents (n-ary, fused operations); the tape stores only their edges,
// in recording order: partial[e] (∂node/∂parent) and link[e] = parent·32 + tag, where the tag is
// set on the node's last edge and 0 on the others: for a scalar node its arity (its edge count,
// 1 to 26), for a vector record (below) its kind (27 to 31). A node
// is recorded only if an operand is active; its edges to constant operands are kept, at fixed
// positions, and point at the constant's slot 0, a sink that is never read (storing them costs
// less than compacting them away). The sweep visits the nodes last to first: it reads a node's
// arity from its last edge, loads and tests the node's adjoint once and adds partial · adjoint to
// each parent, no node table needed. Leaves have no edges at all: a leaf is an adjoint slot bound to
// a parameter. They are recorded in leaf records of one or three leaves bound to consecutive
// parameters (a vertex, an RGB texel, a radiance), each stored once as its first parameter (per
// lane) and its count: the scatter then adds a record as one block without testing its indices.
// Adjoints live in one array indexed by id, leaves below `base`, nodes above, so clearing them
// costs one slot per node, not per edge (a packet slot is W floats).
//
// Vector records: a Vec3 operation whose Jacobian shares its partials between components (a
// weighted sum of vectors, w·I per parent; a cross product; the area normal; a normalisation,
// (I − n̂n̂ᵀ)/|v|) is one record with three output slots, one link per parent component (to the
// sink for constant ones) and only its distinct partials. It takes max(partials, links) entries:
// partials and links each from the record's first entry, the kind on the last link. The sweep
// applies the record's three adjoints to each parent through that Jacobian.
template <class V>
class Tape {
public:
    static constexpr int W = lanes_v<V>;
    using Index = index_of<V>;

    // Vector record kinds (the tag on the record's last link) with their partials; a, b, v0..v2
    // are parent vectors (three links each, in component order).
    enum Kind : std::int32_t {
        kWeighted3 = 27,  // r = w0 v0 + w1 v1 + w2 v2    partials w0, w1, w2
        kWeighted4,       // r = Σ w_j v_j, j < 4         partials w0..w3
        kCross,           // r = a × b                    partials a, b
        kAreaNormal,      // r = (v1 − v0) × (v2 − v0)    partials e1 = v1 − v0, e2 = v2 − v0
        kNormalize,       // r = v/|v|                    partials n̂, 1/|v| (0 for tiny v)
    };
    static constexpr std::size_t partials_of(std::int32_t kind) {
        return kind == kWeighted3 ? 3 : kind == kWeighted4 || kind == kNormalize ? 4 : 6;
    }
    // Entries of each kind: max(partials, links).
    static constexpr std::size_t entries_of(std::int32_t kind) {
        return kind == kWeighted3 ? 9 : kind == kWeighted4 ? 12 : kind == kAreaNormal ? 9 : kind == kCross ? 6 : 4;
    }

    // A Var's node holds its id shifted left by kTagBits (a handle; 0: constant).
    static constexpr int kTagBits = 5;
    static constexpr std::uint32_t kIdStep = 1u << kTagBits;

    // A constant-initialised thread_local with a trivial destructor: no guard, no TLS wrapper
    // call, no null test on the hot path. Storage is allocated by the first push (cold path) and
    // freed at thread exit by an owner registered then.
    PSDR_AD_INLINE static Tape& local() { return tls_; }

    constexpr Tape() = default;
    Tape(const Tape&) = delete;
    Tape& operator=(const Tape&) = delete;

    // Forget the previous path; capacity is kept, so recording allocates nothing after warm-up.
    void clear() {
        n_edges_ = 0;
        n_nodes_ = 0;
        n_leaves_ = 0;
        n_leaf_records_ = 0;
    }
    // Recorded nodes and leaves.
    std::size_t size() const { return node_count() + n_leaves_; }
    std::size_t node_count() const { return n_nodes_; }
    std::size_t edge_count() const { return n_edges_; }
    std::size_t leaf_count() const { return n_leaves_; }

    // Record a node with one edge per argument (each has `.id` and `.d` = ∂node/∂parent; edges to
    // constants have id 0 and land in the sink). At least one id must be non-zero. Variadic, not
    // array arguments: the ids and partials stay in registers (an array would be built on the
    // stack and reloaded, which GCC's SLP vectoriser turns into store-forwarding stalls).
    template <class... E>
    PSDR_AD_INLINE std::uint32_t push(const E&... e) {
        constexpr std::size_t N = sizeof...(E);
        const std::size_t n = n_edges_;
        if (n + N > edge_cap_) [[unlikely]]
            grow_edges(N);
        V* const p = partial_ + n;
        std::int32_t* const l = link_ + n;
        std::size_t k = 0;
        static_assert(N <= kMaxArity, "psdr::ad::Tape: too many edges in one node");
        // The node's last edge carries its arity: the sweep reads it first.
        ((p[k] = e.d, l[k] = std::int32_t(e.id | (k + 1 == N ? N : 0)), ++k), ...);
        n_edges_ = n + N;
        return handle(std::int32_t(++n_nodes_));
    }

    // A vector record of kind K, written in place: the caller stores its partials at p and its
    // links (handles) at l, then commit() sets the kind and allocates the three output slots.
    template <std::int32_t K>
    struct Record {
        V* p;
        std::int32_t* l;
        Tape& tape;
        static constexpr std::size_t kEntries = entries_of(K);
        // The handle of the first output; the others follow at kIdStep.
        PSDR_AD_INLINE std::uint32_t commit() const {
            l[kEntries - 1] |= K;
            tape.n_edges_ += kEntries;
            const std::size_t first = tape.n_nodes_ + 1;
            tape.n_nodes_ += 3;
            return handle(std::int32_t(first));
        }
    };
    template <std::int32_t K>
    PSDR_AD_INLINE Record<K> record() {
        const std::size_t n = n_edges_;
        if (n + Record<K>::kEntries > edge_cap_) [[unlikely]]
            grow_edges(Record<K>::kEntries);
        return {partial_ + n, link_ + n, *this};
    }

    // A leaf whose adjoint goes to the given parameter of each lane. A packet lane may name none
    // (kNoParam / -1); a scalar leaf always names one (param() records no leaf for kNoParam).
    PSDR_AD_INLINE std::uint32_t leaf(Index param) { return leaves<1>(param); }

    // A record of N leaves for the consecutive parameters first, first + 1, ... of each lane (a
    // -1 lane names none of them), e.g. a vertex position: one capacity check and one record for
    // all N. Returns the id of the first; leaf i has id first − i.
    template <int N>
    PSDR_AD_INLINE std::uint32_t leaves(Index first) {
        static_assert(N == 1 || N == 3, "psdr::ad::Tape: leaf records hold one or three leaves");
        const std::size_t k = n_leaves_, r = n_leaf_records_;
        if (k + N > leaf_cap_) [[unlikely]]
            grow_leaves(N);  // records never outnumber leaves
        leaf_first_[r] = first;
        leaf_count_[r] = N;
        n_leaves_ = k + N;
        n_leaf_records_ = r + 1;
        return handle(-std::int32_t(k + 1));
    }
    // The handle of leaf i of a leaves<N> record whose first handle is `first`.
    static constexpr std::uint32_t leaf_handle(std::uint32_t first, int i) {
        return first - std::uint32_t(i) * kIdStep;
    }

    // Reverse sweep from node `out` seeded with `seed`. A zero adjoint lane contributes exactly
    // zero (never 0 * inf), so untaken branches and masked-off lanes cannot poison the result.
    // Nodes recorded after `out` have zero adjoints and contribute nothing.
    void backward(std::uint32_t out, V seed) {
        const std::size_t n = n_leaves_ + n_nodes_ + 1;
        if (n > adj_cap_) [[unlikely]]
            grow_adjoints(n);
        std::memset(static_cast<void*>(adj_), 0, n * sizeof(V));
        swept_leaves_ = n_leaves_;
        swept_records_ = n_leaf_records_;
        swept_nodes_ = n_nodes_;
        V* const base = adj_ + n_leaves_;
        if (out == 0) return;
        base[slot(out)] = seed;
        const V* const partial = partial_;
        const std::int32_t* const link = link_;
        std::size_t e = n_edges_;
        // Node by node, last to first: its adjoint is loaded and tested once, then each edge adds
        // partial · adjoint to its parent. A zero adjoint (lane) adds exactly nothing, never 0 · inf.
        for (std::size_t node = n_nodes_; node > 0; --node) {
            const std::int32_t tag = link[e - 1] & kTagMask;
            if (tag >= kWeighted3) {
                sweep_record(tag, base, partial, link, e, node);
                node -= 2;
                continue;
            }
            const std::size_t arity = std::size_t(tag);
            const V a = base[node];
            if constexpr (W == 1) {
                if (a == 0.f) e -= arity;
                else
                    spread<false>(base, partial, link, e, arity, a, true);
            } else {
                // Usually every lane or none is live: a predicted branch then keeps the mask off
                // the chain of dependent adjoint updates.
                const auto live = a != 0.f;
                const unsigned bits = lane_bits<W>(live);
                if (bits == (1u << W) - 1) spread<false>(base, partial, link, e, arity, a, live);
                else if (bits == 0)
                    e -= arity;
                else
                    spread<true>(base, partial, link, e, arity, a, live);
            }
        }
    }

    // After backward: adjoint of a node or leaf id (zero for 0, i.e. constants).
    V adjoint(std::uint32_t id) const {
        const std::int32_t i = slot(id);
        if (i == 0 || i > std::int32_t(swept_nodes_) || -i > std::int32_t(swept_leaves_)) return V{};
        return adj_[std::ptrdiff_t(swept_leaves_) + i];
    }

    // After backward: d(out)/d(param) summed over all reads of that parameter (per lane).
    V derivative(ParamIndex param) const {
        V d{};
        for_each_leaf([&d, param](const Index& first, std::int32_t i, const V& a) {
            if constexpr (W == 1) {
                if (ParamIndex(first + i) == param) d += a;
            } else {
                for (int j = 0; j < W; ++j)
                    if (first[j] != -1 && ParamIndex(first[j] + i) == param) d[j] += a[j];
            }
        });
        return d;
    }

    // After backward: visit(param, adjoint) for every leaf adjoint (per lane), in leaf order.
    // Lanes that read the same parameter are visited once each; zero adjoints (masked lanes) are
    // skipped.
    template <class Visit>
    PSDR_AD_INLINE void for_each_adjoint(Visit&& visit) const {
        for_each_leaf([&visit](const Index& first, std::int32_t i, const V& a) {
            if constexpr (W == 1) {
                if (a != 0.f) visit(ParamIndex(first + i), float(a));
            } else {
                // One test per leaf, then only the lanes that carry something (usually all or
                // none: a data-dependent branch per lane mispredicts).
                for (unsigned bits = lane_bits<W>((a != 0.f) & (first != -1)); bits; bits &= bits - 1) {
                    const int j = __builtin_ctz(bits);
                    visit(ParamIndex(first[j] + i), float(a[j]));
                }
            }
        });
    }

    // After backward: whether every leaf adjoint bound to a parameter is finite (all lanes), so
    // that an estimator can drop a path whose gradient overflowed before adding any of it. Scalar
    // leaves always name a parameter and sit in contiguous slots: one branch-free pass.
    bool adjoints_finite() const {
        bool finite = true;
        if constexpr (W == 1) {
            for (std::size_t k = 0; k < swept_leaves_; ++k) finite &= std::abs(adj_[k]) <= FLT_MAX;
        } else {
            for_each_adjoint([&finite](ParamIndex, float a) { finite &= std::abs(a) <= FLT_MAX; });
        }
        return finite;
    }

    // After backward: add every leaf adjoint to its parameter. Scalar leaves all name a parameter
    // and a zero adjoint adds exactly zero, so the scalar loop tests nothing (on a contributing
    // path the tests only cost: almost no adjoint is zero). A packet adds a record of three leaves
    // whose lanes all name parameters (a vertex, an RGB texel, a radiance) as one block per lane.
    void scatter(GradientBuffer& g) const {
        double* const sum = g.data();
        if constexpr (W == 1) {
            for_each_leaf_record([sum](std::int32_t first, std::int32_t n, const float* a) {
                double* const s = sum + first;  // (through for_each_leaf: 43 more instructions per path)
                s[0] += double(a[0]);
                if (n == 3) s[1] += double(a[-1]), s[2] += double(a[-2]);
            });
        } else {
            for_each_leaf_record([sum](const Index& first, std::int32_t n, const V* a) {
                if (n == 3 && all(first != -1)) {
                    add_block(sum, first, a[0], a[-1], a[-2]);
                } else {
                    // Some lanes name no parameter: leaf by leaf, those lanes staying -1.
                    for (std::int32_t i = 0; i < n; ++i) add_leaf(sum, select(first != -1, first + i, first), a[-i]);
                }
            });
        }
    }

private:
    static thread_local Tape tls_;

    // visit(first, count, a) for each leaf record of the last sweep, in recording order: its first
    // parameter (per lane), its number of leaves, and a, where a[-i] is the adjoint of its leaf i.
    template <class Visit>
    PSDR_AD_INLINE void for_each_leaf_record(Visit&& visit) const {
        const V* a = adj_ + swept_leaves_ - 1;
        for (std::size_t r = 0; r < swept_records_; ++r) {
            const std::int32_t n = leaf_count_[r];
            visit(leaf_first_[r], n, a);
            a -= n;
        }
    }
    // visit(first, i, adjoint) for leaf i of each leaf record, in leaf order. A record holds one
    // or three leaves: two shapes, not a loop over the count (which costs twice the instructions).
    template <class Visit>
    PSDR_AD_INLINE void for_each_leaf(Visit&& visit) const {
        for_each_leaf_record([&visit](const Index& first, std::int32_t n, const V* a) {
            visit(first, 0, a[0]);
            if (n == 3) visit(first, 1, a[-1]), visit(first, 2, a[-2]);
        });
    }
    // sum[p] += a per lane, skipping dead lanes (zero adjoint or no parameter). Lanes that share
    // one parameter (the radiance, the vertices of a triangle that every lane hit) are summed in
    // registers and added once: an add per lane would chain its read-modify-writes of one entry
    // through store forwarding.
    PSDR_AD_INLINE static void add_leaf(double* sum, Index p, V a) {
        const unsigned live = lane_bits<W>((a != 0.f) & (p != -1));
        if (live == 0) return;
        if (all(p == p[0])) {
            sum[p[0]] += sum_lanes(a);
        } else if (all(p != -1)) {
            add_lanes(sum, p, a);  // no per-lane tests: a zero adjoint adds exactly zero
        } else {
            for (unsigned bits = live; bits; bits &= bits - 1) {
                const int j = __builtin_ctz(bits);
                sum[p[j]] += double(a[j]);
            }
        }
    }
    // sum[p + c] += a_c for c < 3, per lane (every lane names parameters).
    PSDR_AD_INLINE static void add_block(double* sum, const Index& p, V a0, V a1, V a2) {
        if (all(p == p[0])) {
            double* const s = sum + p[0];
            s[0] += sum_lanes(a0);
            s[1] += sum_lanes(a1);
            s[2] += sum_lanes(a2);
        } else {
            add_lanes3(sum, p, a0, a1, a2);
        }
    }

    // The adjoint slot of an edge's parent. link & ~kTagMask is the parent id times 32, i.e.
    // already the byte offset of a 32-byte packet slot (W = 8; W = 16 scales it by 2 in the
    // address): one AND instead of shifting down and up.
    PSDR_AD_INLINE static V* parent_slot(V* base, std::int32_t link) {
        if constexpr (sizeof(V) % 32 == 0) {
            const std::ptrdiff_t bytes = std::ptrdiff_t(link & ~kTagMask) * std::ptrdiff_t(sizeof(V) / 32);
            return reinterpret_cast<V*>(reinterpret_cast<char*>(base) + bytes);
        } else {
            return base + (link >> kTagBits);
        }
    }
    // A vector parent's three component links l[0..2]: adjoints += (x, y, z), or += w·(x, y, z).
    PSDR_AD_INLINE static void add3(V* base, const std::int32_t* l, V x, V y, V z) {
        *parent_slot(base, l[0]) += x;
        *parent_slot(base, l[1]) += y;
        *parent_slot(base, l[2]) += z;
    }
    PSDR_AD_INLINE static void madd3(V* base, const std::int32_t* l, V w, V x, V y, V z) {
        V *const tx = parent_slot(base, l[0]), *const ty = parent_slot(base, l[1]), *const tz = parent_slot(base, l[2]);
        *tx = fma(w, x, *tx);
        *ty = fma(w, y, *ty);
        *tz = fma(w, z, *tz);
    }
    // The sweep of the vector record of kind `kind` that ends at entry e and output slot `node`:
    // its three adjoints applied to its parents; leaves e at its first entry. A record whose
    // adjoints are zero (in every lane) is skipped; in a packet with some live lanes the partials
    // of the others are zeroed first, so they add exactly nothing.
    PSDR_AD_INLINE static void sweep_record(std::int32_t kind, V* base, const V* partial, const std::int32_t* link,
                                            std::size_t& e, std::size_t node) {
        e -= entries_of(kind);
        const V ax = base[node - 2], ay = base[node - 1], az = base[node];
        const std::int32_t* const l = link + e;
        const V* p = partial + e;
        V masked[6];
        if constexpr (W == 1) {
            if (ax == 0.f && ay == 0.f && az == 0.f) return;
        } else {
            const auto live = (ax != 0.f) | (ay != 0.f) | (az != 0.f);
            const unsigned bits = lane_bits<W>(live);
            if (bits == 0) return;
            if (bits != (1u << W) - 1) {
                for (std::size_t i = 0; i < partials_of(kind); ++i) masked[i] = select(live, p[i], V{});
                p = masked;
            }
        }
        switch (kind) {
            case kWeighted4:
                madd3(base, l + 9, p[3], ax, ay, az);
                [[fallthrough]];
            case kWeighted3:
                for (int j = 0; j < 3; ++j) madd3(base, l + 3 * j, p[j], ax, ay, az);
                break;
            case kCross:  // r = A × B: ∂(r·a)/∂A = g = B × a, ∂/∂B = h = a × A
            case kAreaNormal: {  // r = e1 × e2, e1 = v1 − v0, e2 = v2 − v0: ∂/∂v1 = g, ∂/∂v2 = h, ∂/∂v0 = −(g + h)
                const V gx = p[4] * az - p[5] * ay, gy = p[5] * ax - p[3] * az, gz = p[3] * ay - p[4] * ax;
                const V hx = ay * p[2] - az * p[1], hy = az * p[0] - ax * p[2], hz = ax * p[1] - ay * p[0];
                const std::int32_t* const lv = kind == kCross ? l : l + 3;
                add3(base, lv, gx, gy, gz);
                add3(base, lv + 3, hx, hy, hz);
                if (kind == kAreaNormal) add3(base, l, -(gx + hx), -(gy + hy), -(gz + hz));
                break;
            }
            default: {  // kNormalize: ∂/∂v = (a − n̂ (n̂·a)) / |v|
                const V s = fma(p[0], ax, fma(p[1], ay, p[2] * az));
                add3(base, l, (ax - p[0] * s) * p[3], (ay - p[1] * s) * p[3], (az - p[2] * s) * p[3]);
            }
        }
    }
    // The `arity` edges below e (one node's): parent += partial · a, with the partials of
    // inactive lanes zeroed when Masked. Leaves e at the node's first edge.
    template <bool Masked>
    PSDR_AD_INLINE static void spread(V* base, const V* partial, const std::int32_t* link, std::size_t& e,
                                      std::size_t arity, V a, mask_of<V> live) {
        for (const std::size_t end = e - arity; e > end;) {
            --e;
            V* const t = parent_slot(base, link[e]);
            if constexpr (Masked) *t = fma(select(live, partial[e], V{}), a, *t);
            else
                *t = fma(partial[e], a, *t);
        }
    }

    // Ids are signed and shifted left by kTagBits in the links: both counts stay below 2^26 (a
    // record has at least as many entries as outputs, so ids never outnumber entries).
    static constexpr std::int32_t kTagMask = (1 << kTagBits) - 1;
    // A Var's `node` is its id already shifted into link position (a handle): recording an edge
    // is then one OR with the tag, no shift. slot() is the id back, the adjoint's index.
    static constexpr std::uint32_t handle(std::int32_t id) { return std::uint32_t(id) << kTagBits; }
    static constexpr std::int32_t slot(std::uint32_t handle) { return std::int32_t(handle) >> kTagBits; }
    static constexpr std::size_t kMaxArity = 26;
    static_assert(kMaxArity < std::size_t(kWeighted3) && kNormalize <= kTagMask,
                  "psdr::ad::Tape: arities and record kinds share the tag");
    static constexpr std::size_t kMaxIds = std::size_t(1) << (31 - kTagBits);

    struct Owner {
        ~Owner() { tls_.release(); }
    };
    [[gnu::noinline, gnu::cold]] static void own() {
        static thread_local Owner owner;
        (void)&owner;
    }

    template <class E>
    static E* regrow(E* p, std::size_t used, std::size_t n) {
        E* q = new E[n];
        if (used) std::copy(p, p + used, q);
        delete[] p;
        return q;
    }
    static std::size_t next_capacity(std::size_t cap, std::size_t need, std::size_t min) {
        std::size_t c = std::max(cap * 2, min);
        while (c < need) c *= 2;
        if (c > kMaxIds) throw std::length_error("psdr::ad::Tape: too many edges or leaves in one path");
        return c;
    }
    [[gnu::noinline, gnu::cold]] void grow_edges(std::size_t extra) {
        own();
        const std::size_t c = next_capacity(edge_cap_, n_edges_ + extra, 4096);
        partial_ = regrow(partial_, n_edges_, c);
        link_ = regrow(link_, n_edges_, c);
        edge_cap_ = c;
    }
    [[gnu::noinline, gnu::cold]] void grow_leaves(std::size_t extra) {
        own();
        const std::size_t c = next_capacity(leaf_cap_, n_leaves_ + extra, 256);
        leaf_first_ = regrow(leaf_first_, n_leaf_records_, c);
        leaf_count_ = regrow(leaf_count_, n_leaf_records_, c);
        leaf_cap_ = c;
    }
    [[gnu::noinline, gnu::cold]] void grow_adjoints(std::size_t n) {
        own();
        const std::size_t c = next_capacity(adj_cap_, n, 4096);
        delete[] adj_;
        adj_ = new V[c];
        adj_cap_ = c;
    }
    void release() {
        delete[] partial_;
        delete[] link_;
        delete[] leaf_first_;
        delete[] leaf_count_;
        delete[] adj_;
        partial_ = nullptr;
        link_ = nullptr;
        leaf_first_ = nullptr;
        leaf_count_ = nullptr;
        adj_ = nullptr;
        edge_cap_ = leaf_cap_ = adj_cap_ = 0;
        clear();
    }

    // Raw pointers (trivial destructor, see local()). Counts are std::size_t so that the
    // float/int32 stores of an edge cannot alias them under type-based alias analysis: the
    // compiler keeps them in registers from one recorded operation to the next.
    V* partial_ = nullptr;
    std::int32_t* link_ = nullptr;
    Index* leaf_first_ = nullptr;  // per leaf record
    std::int32_t* leaf_count_ = nullptr;
    V* adj_ = nullptr;
    std::size_t n_edges_ = 0, n_nodes_ = 0, edge_cap_ = 0;
    std::size_t n_leaves_ = 0, n_leaf_records_ = 0, leaf_cap_ = 0;  // leaves: adjoint slots
    std::size_t adj_cap_ = 0, swept_leaves_ = 0, swept_records_ = 0, swept_nodes_ = 0;
};

template <class V>
constinit thread_local Tape<V> Tape<V>::tls_{};

}  // namespace psdr::ad
