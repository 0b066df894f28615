// Var<V>: a taped scalar (V = float) or taped packet (V = float packet). Operations on active
// values push one node each onto the thread-local tape; constants are never recorded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <psdr/ad/float_math.h>
#include <psdr/ad/packet.h>
#include <psdr/ad/tape.h>

namespace psdr::ad {

template <class V>
struct Var {
    using Mask = mask_of<V>;

    V val{};                 // primal value (W lanes for packets)
    std::uint32_t node = 0;  // tape id: > 0 node, < 0 (as int32) leaf, 0 = constant (inactive)

    Var() = default;
    Var(float c) : val(splat<V>(c)) {}
    Var(V c) requires Pack<V> : val(c) {}
    Var(V v, std::uint32_t n) : val(v), node(n) {}

    bool active() const { return node != 0; }

    // ---- recording: one node per active result with one edge per active operand; the local
    // partials are computed in the forward pass.
    struct Edge {
        std::uint32_t id;
        V d;
    };
    // This operand as a parent with partial d (0 id: a constant, no edge is stored).
    PSDR_AD_INLINE Edge edge(V d) const { return {node, d}; }

    PSDR_AD_INLINE static Var record(V r, const Var& x, V dx) {
        if (!x.node) return Var(r, 0);
        return Var(r, Tape<V>::local().push(x.edge(dx)));
    }
    // A constant operand gets no edge: binary operations with a constant (scaling by a weight,
    // 1/x) are frequent, and the branch is per call site, so it predicts.
    PSDR_AD_INLINE static Var record(V r, const Var& x, V dx, const Var& y, V dy) {
        if (!y.node) return record(r, x, dx);
        if (!x.node) return Var(r, Tape<V>::local().push(y.edge(dy)));
        return Var(r, Tape<V>::local().push(x.edge(dx), y.edge(dy)));
    }
    // n-ary node (fused operations): record_n(r, a.edge(da), b.edge(db), ...).
    template <class... E>
    PSDR_AD_INLINE static Var record_n(V r, const E&... e) {
        if (!(e.id | ...)) return Var(r, 0);
        return Var(r, Tape<V>::local().push(e...));
    }

    // ---- arithmetic (hidden friends: float and V operands convert to constants)
    PSDR_AD_INLINE friend Var operator+(const Var& x, const Var& y) {
        return record(x.val + y.val, x, splat<V>(1.f), y, splat<V>(1.f));
    }
    PSDR_AD_INLINE friend Var operator-(const Var& x, const Var& y) {
        return record(x.val - y.val, x, splat<V>(1.f), y, splat<V>(-1.f));
    }
    PSDR_AD_INLINE friend Var operator*(const Var& x, const Var& y) {
        return record(x.val * y.val, x, y.val, y, x.val);
    }
    PSDR_AD_INLINE friend Var operator/(const Var& x, const Var& y) {
        const V r = x.val / y.val, inv = 1.f / y.val;
        return record(r, x, inv, y, -r * inv);
    }
    PSDR_AD_INLINE friend Var operator-(const Var& x) { return record(-x.val, x, splat<V>(-1.f)); }
    PSDR_AD_INLINE friend Var operator+(const Var& x) { return x; }
    PSDR_AD_INLINE Var& operator+=(const Var& y) { return *this = *this + y; }
    PSDR_AD_INLINE Var& operator-=(const Var& y) { return *this = *this - y; }
    PSDR_AD_INLINE Var& operator*=(const Var& y) { return *this = *this * y; }
    PSDR_AD_INLINE Var& operator/=(const Var& y) { return *this = *this / y; }

    // ---- comparisons act on primal values and yield a mask (bool for scalars)
    PSDR_AD_INLINE friend Mask operator<(const Var& x, const Var& y) { return x.val < y.val; }
    PSDR_AD_INLINE friend Mask operator<=(const Var& x, const Var& y) { return x.val <= y.val; }
    PSDR_AD_INLINE friend Mask operator>(const Var& x, const Var& y) { return x.val > y.val; }
    PSDR_AD_INLINE friend Mask operator>=(const Var& x, const Var& y) { return x.val >= y.val; }
    PSDR_AD_INLINE friend Mask operator==(const Var& x, const Var& y) { return x.val == y.val; }
    PSDR_AD_INLINE friend Mask operator!=(const Var& x, const Var& y) { return x.val != y.val; }

    // ---- selection: scalars pick a Var (no node); packets blend lanes with 1/0 partials
    PSDR_AD_INLINE friend Var select(const Mask& m, const Var& a, const Var& b) {
        if constexpr (!Pack<V>) {
            return m ? a : b;
        } else {
            const V r = ad::select(m, a.val, b.val);
            if (a.node == b.node) return Var(r, a.node);
            const V one = splat<V>(1.f);
            return record(r, a, ad::select(m, one, V{}), b, ad::select(m, V{}, one));
        }
    }
    // Ties send the gradient to the first operand (clamp: to x).
    PSDR_AD_INLINE friend Var min(const Var& a, const Var& b) { return select(b.val < a.val, b, a); }
    PSDR_AD_INLINE friend Var max(const Var& a, const Var& b) { return select(a.val < b.val, b, a); }
    PSDR_AD_INLINE friend Var clamp(const Var& x, const Var& lo, const Var& hi) { return min(max(x, lo), hi); }

    // One node with up to three edges.
    PSDR_AD_INLINE friend Var fma(const Var& a, const Var& b, const Var& c) {
        const V r = ad::fma(a.val, b.val, c.val);
        return record_n(r, a.edge(b.val), b.edge(a.val), c.edge(splat<V>(1.f)));
    }

    // ---- elementary functions; subgradient conventions are listed in docs/ad.md
    PSDR_AD_INLINE friend Var sqrt(const Var& x) {
        const V r = ad::sqrt(x.val);
        if (!x.node) return Var(r, 0);
        return record(r, x, ad::select(r > 0.f, 0.5f / r, V{}));  // d/dx at 0 := 0
    }
    // sqrt(max(x, 0)): for radicands that may round slightly negative.
    PSDR_AD_INLINE friend Var safe_sqrt(const Var& x) {
        const V r = ad::sqrt(ad::max(x.val, V{}));
        if (!x.node) return Var(r, 0);
        return record(r, x, ad::select(r > 0.f, 0.5f / r, V{}));
    }
    PSDR_AD_INLINE friend Var rsqrt(const Var& x) {
        const V r = ad::rsqrt(x.val);
        return record(r, x, -0.5f * r * r * r);
    }
    PSDR_AD_INLINE friend Var exp(const Var& x) {
        const V r = ad::exp(x.val);
        return record(r, x, r);
    }
    PSDR_AD_INLINE friend Var log(const Var& x) {
        const V r = ad::log(x.val);
        if (!x.node) return Var(r, 0);
        return record(r, x, 1.f / x.val);
    }
    PSDR_AD_INLINE friend Var pow(const Var& x, const Var& y) {
        const V r = ad::pow(x.val, y.val);
        if (!(x.node | y.node)) return Var(r, 0);
        const V dx = x.node ? y.val * ad::pow(x.val, y.val - 1.f) : V{};
        const V dy = y.node ? ad::select(x.val > 0.f, r * ad::log(x.val), V{}) : V{};  // 0 at x <= 0
        return record(r, x, dx, y, dy);
    }
    PSDR_AD_INLINE friend Var sin(const Var& x) {
        const V r = ad::sin(x.val);
        if (!x.node) return Var(r, 0);
        return record(r, x, ad::cos(x.val));
    }
    PSDR_AD_INLINE friend Var cos(const Var& x) {
        const V r = ad::cos(x.val);
        if (!x.node) return Var(r, 0);
        return record(r, x, -ad::sin(x.val));
    }
    // The primal clamps to [-1, 1]; outside the open interval the derivative is 0 (the clamp's).
    PSDR_AD_INLINE friend Var acos(const Var& x) {
        const V r = ad::acos(x.val);
        if (!x.node) return Var(r, 0);
        const V s = (1.f - x.val) * (1.f + x.val);
        return record(r, x, ad::select(s > 0.f, -ad::rsqrt(s), V{}));
    }
    PSDR_AD_INLINE friend Var atan2(const Var& y, const Var& x) {
        const V r = ad::atan2(y.val, x.val);
        if (!(x.node | y.node)) return Var(r, 0);
        const V r2 = x.val * x.val + y.val * y.val;
        const auto ok = r2 > 0.f;
        return record(r, y, ad::select(ok, x.val / r2, V{}), x, ad::select(ok, -y.val / r2, V{}));
    }
    // sign(x), with 0 at x = 0.
    PSDR_AD_INLINE friend Var abs(const Var& x) {
        const V one = splat<V>(1.f);
        return record(ad::abs(x.val), x, ad::select(x.val > 0.f, one, ad::select(x.val < 0.f, -one, V{})));
    }
    // Piecewise constant: detached.
    PSDR_AD_INLINE friend Var floor(const Var& x) { return Var(ad::floor(x.val), 0); }

    PSDR_AD_INLINE friend V value(const Var& x) { return x.val; }
    PSDR_AD_INLINE friend Var detach(const Var& x) { return Var(x.val, 0); }
};

using Real = Var<float>;    // taped scalar
using RealP = Var<FloatP>;  // taped packet of kWidth paths

}  // namespace psdr::ad
