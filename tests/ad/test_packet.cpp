// Packets: the same generic code instantiated on Var<packet> equals Var<float> lane by lane
// (values and gradients), masked-off lanes contribute nothing, and lanes reading the same
// parameter sum their adjoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <psdr/ad/ad.h>

namespace psdr::ad {
namespace {

// Distance in units in the last place between two floats (0 = bit-identical, +-0 are equal).
std::int64_t ulp_distance(float a, float b) {
    auto ordered = [](float f) {
        std::int32_t i;
        std::memcpy(&i, &f, 4);
        return i < 0 ? std::int64_t(std::numeric_limits<std::int32_t>::min()) - i : std::int64_t(i);
    };
    return std::abs(ordered(a) - ordered(b));
}

template <class T>
T from_lanes(const float* a) {
    if constexpr (lanes_of<T> == 1) return T(a[0]);
    else {
        value_t<T> v;
        for (int l = 0; l < lanes_of<T>; ++l) v[l] = a[l];
        return T(v);
    }
}
template <class T>
index_t<T> index_from_lanes(const std::int32_t* a) {
    if constexpr (lanes_of<T> == 1) return a[0];
    else {
        index_t<T> v;
        for (int l = 0; l < lanes_of<T>; ++l) v[l] = a[l];
        return v;
    }
}
template <class T>
mask_t<T> mask_from_lanes(const bool* a) {
    if constexpr (lanes_of<T> == 1) return a[0];
    else {
        mask_t<T> m;
        for (int l = 0; l < lanes_of<T>; ++l) m[l] = a[l] ? -1 : 0;
        return m;
    }
}

// Parameter layout: triangles (9 floats each) from 0, light radiance at 900, texture at 1000.
constexpr ParamIndex kRadiance = 900, kTexture = 1000;
constexpr int kTexW = 8, kTexH = 8, kTris = 100;
constexpr std::size_t kParams = kTexture + 3 * kTexW * kTexH;

struct Lanes {  // per-path inputs, one entry per lane (16 = the widest packet)
    float b1[16], b2[16], u[16], v[16];
    std::int32_t tri[16];
    bool active[16];
};

// A path contribution exercising every operation, including divergent branches.
template <class T>
T contribution(const std::vector<float>& params, const Lanes& in, int lane0) {
    const mask_t<T> active = mask_from_lanes<T>(in.active + lane0);
    const index_t<T> tri = index_from_lanes<T>(in.tri + lane0) * 9;
    auto vertex = [&](int k) { return gather_param_vec3<T>(params.data(), tri + 3 * k, 0, active); };
    const Vec3<T> v0 = vertex(0), v1 = vertex(1), v2 = vertex(2);
    const T b1 = from_lanes<T>(in.b1 + lane0), b2 = from_lanes<T>(in.b2 + lane0);
    const Vec3<T> e1 = v1 - v0, e2 = v2 - v0;
    const Vec3<T> x = v0 + e1 * b1 + e2 * b2;
    const Vec3<T> n = normalize(cross(e1, e2));
    const Vec3<T> y(0.3f, 0.2f, 2.f), ny(0.f, 0.f, -1.f);
    const T G = geometry_term(x, n, y, ny);
    const Vec3<T> Le(param<T>(params[kRadiance], kRadiance), param<T>(params[kRadiance + 1], kRadiance + 1),
                     param<T>(params[kRadiance + 2], kRadiance + 2));
    const Vec2<T> uv(from_lanes<T>(in.u + lane0), from_lanes<T>(in.v + lane0));
    const Vec3<T> albedo = bilinear(TextureRef{params.data() + kTexture, kTexW, kTexH, kTexture}, uv, active);
    const T c = dot(n, normalize(y - x));
    const T branch = select(c > 0.5f, acos(c) * exp(-c), pow(abs(c), 1.5f) + safe_sqrt(c));
    const T z = atan2(x.y, x.x) * sin(x.z) + cos(b1 * x.x) + log(1.f + dot(x, x)) + rsqrt(2.f + b2 * x.y);
    const T m = clamp(max(x.x, x.y), T(-0.5f), T(0.6f)) + min(x.z, b2) + fma(x.x, x.y, x.z) / (3.f + x.z);
    const Vec3<T> f = albedo * Le * (G * branch);
    return f.x + f.y * 2.f + f.z * 0.5f + z * 0.01f + m * 0.1f;
}

// The same inputs without any select (no normalize, no branch): packets record exactly the
// scalar tape, lane by lane.
template <class T>
T smooth_contribution(const std::vector<float>& params, const Lanes& in, int lane0) {
    const index_t<T> tri = index_from_lanes<T>(in.tri + lane0) * 9;
    auto vertex = [&](int k) {
        return Vec3<T>(gather_param<T>(params.data(), tri + 3 * k, 0),
                       gather_param<T>(params.data(), tri + 3 * k + 1, 0),
                       gather_param<T>(params.data(), tri + 3 * k + 2, 0));
    };
    const Vec3<T> v0 = vertex(0), v1 = vertex(1), v2 = vertex(2);
    const T b1 = from_lanes<T>(in.b1 + lane0), b2 = from_lanes<T>(in.b2 + lane0);
    const Vec3<T> x = v0 + (v1 - v0) * b1 + (v2 - v0) * b2;
    const Vec3<T> n = cross(v1 - v0, v2 - v0);
    const Vec3<T> d = Vec3<T>(0.3f, 0.2f, 2.f) - x;
    const T r2 = dot(d, d);
    const Vec2<T> uv(from_lanes<T>(in.u + lane0), from_lanes<T>(in.v + lane0));
    const Vec3<T> albedo = bilinear(TextureRef{params.data() + kTexture, kTexW, kTexH, kTexture}, uv);
    const T c = dot(n, d) * rsqrt(r2) / sqrt(dot(n, n));
    return (albedo.x + albedo.y * exp(-c) + albedo.z * acos(c * 0.5f)) * pow(r2, -1.5f) + atan2(x.y, x.x) * sin(x.z) +
           log(r2);
}

std::vector<float> make_params() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> U(-1.f, 1.f);
    std::vector<float> p(kParams);
    for (int t = 0; t < kTris; ++t) {
        float* v = &p[std::size_t(9 * t)];
        for (int k = 0; k < 9; ++k) v[k] = 0.6f * U(rng);
        for (int k = 0; k < 3; ++k) v[3 * k + 2] = 0.2f * U(rng);
    }
    for (int k = 0; k < 9; ++k) p[std::size_t(9 * (kTris - 1) + k)] = 0.f;  // degenerate triangle
    p[kRadiance] = 4.f;
    p[kRadiance + 1] = 3.f;
    p[kRadiance + 2] = 2.f;
    for (std::size_t i = kTexture; i < kParams; ++i) p[i] = 0.5f + 0.4f * U(rng);
    return p;
}

template <class V>
class AdPacket : public ::testing::Test {};
using Widths = ::testing::Types<PackF<4>, PackF<8>, FloatP>;
TYPED_TEST_SUITE(AdPacket, Widths);

// Bound: values are bit-identical (0 ulp). Gradients are bit-identical where no packet select
// sits between a parameter and its uses (see SmoothContributionIsBitIdentical); a packet select
// is a node (a scalar select is not), which can change the order in which the sweep sums the
// terms of an adjoint. We therefore bound |g_packet - g_scalar| by 2 ulp of the lane's largest
// gradient component (the scale of the summed terms); observed: 0 (bit-identical) at W = 4, 8, 16.
template <class V>
void compare_lanes(bool smooth, double& worst_value_ulp, double& worst_grad_ulp) {
    constexpr int W = lanes_v<V>;
    const std::vector<float> params = make_params();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0.f, 1.f);
    worst_value_ulp = worst_grad_ulp = 0;
    for (int round = 0; round < 20; ++round) {
        Lanes in{};
        for (int l = 0; l < W; ++l) {
            in.b1[l] = 0.5f * U(rng);
            in.b2[l] = 0.5f * U(rng);
            in.u[l] = 2.f * U(rng) - 0.5f;
            in.v[l] = 2.f * U(rng) - 0.5f;
            in.tri[l] = std::int32_t(U(rng) * (kTris - 1));
            in.active[l] = smooth || (l + round) % 3 != 0;
            if (!in.active[l]) {  // garbage in masked lanes: degenerate triangle, NaN uv
                in.tri[l] = kTris - 1;
                in.u[l] = std::numeric_limits<float>::quiet_NaN();
            }
        }
        float seeds[16];
        for (int l = 0; l < W; ++l) seeds[l] = 0.5f + U(rng);
        auto eval = [&](auto tag, int lane0) {
            using T = decltype(tag);
            return smooth ? smooth_contribution<T>(params, in, lane0) : contribution<T>(params, in, lane0);
        };

        begin_path<Var<V>>();
        const Var<V> out = eval(Var<V>{}, 0);
        GradientBuffer gp(kParams);
        backward(out, from_lanes<Var<V>>(seeds), mask_from_lanes<Var<V>>(in.active), gp);
        std::vector<V> dp(kParams);
        for (ParamIndex i = 0; i < kParams; ++i) dp[i] = derivative<V>(i);

        GradientBuffer gs(kParams);
        for (int l = 0; l < W; ++l) {
            if (!in.active[l]) {
                for (ParamIndex i = 0; i < kParams; ++i) ASSERT_EQ(dp[i][l], 0.f) << "masked lane " << l;
                continue;
            }
            begin_path<Real>();
            const Real s = eval(Real{}, l);
            backward(s, seeds[l], gs);
            worst_value_ulp = std::max(worst_value_ulp, double(ulp_distance(s.val, out.val[l])));
            std::vector<float> ds(kParams);
            float scale = 0;
            for (ParamIndex i = 0; i < kParams; ++i) {
                ds[i] = derivative<float>(i);
                ASSERT_TRUE(std::isfinite(ds[i]));
                scale = std::max(scale, std::abs(ds[i]));
            }
            const double ulp = std::ldexp(1.0, std::ilogb(scale) - 23);
            for (ParamIndex i = 0; i < kParams; ++i)
                worst_grad_ulp = std::max(worst_grad_ulp, std::abs(double(ds[i]) - dp[i][l]) / ulp);
        }
        // The packet's scatter equals the sum of the scalar scatters.
        for (ParamIndex i = 0; i < kParams; ++i) ASSERT_NEAR(gp[i], gs[i], 1e-6 * std::max(1.0, std::abs(gs[i]))) << i;
        ASSERT_EQ(gp.count_nonzero(), gs.count_nonzero());
    }
}

TYPED_TEST(AdPacket, LanesEqualScalarIncludingMaskedLanes) {
    double value_ulp, grad_ulp;
    compare_lanes<TypeParam>(false, value_ulp, grad_ulp);
    EXPECT_EQ(value_ulp, 0.0);
    EXPECT_LE(grad_ulp, 2.0);
    ::testing::Test::RecordProperty("worst_grad_ulp_of_scale", std::to_string(grad_ulp));
}

TYPED_TEST(AdPacket, SmoothContributionIsBitIdentical) {
    double value_ulp, grad_ulp;
    compare_lanes<TypeParam>(true, value_ulp, grad_ulp);
    EXPECT_EQ(value_ulp, 0.0);
    EXPECT_EQ(grad_ulp, 0.0);
}

// Every lane reads the same texels: the gradient buffer holds the sum over lanes.
TYPED_TEST(AdPacket, ManyLanesScatterToOneTexelSum) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    std::vector<float> tex(3 * 4 * 4, 0.5f);
    begin_path<T>();
    // s = 1.25, t = 2.75 in every lane: weights 3/16, 1/16, 9/16, 3/16 (exact in binary).
    const Vec3<T> c = bilinear(TextureRef{tex.data(), 4, 4, 0}, Vec2<T>(T(1.75f / 4), T(3.25f / 4)));
    float seeds[16];
    double seed_sum = 0;
    for (int l = 0; l < W; ++l) seed_sum += seeds[l] = float(l + 1);
    GradientBuffer g(tex.size());
    backward(c.x, from_lanes<T>(seeds), g);
    EXPECT_EQ(g[ParamIndex(3 * (2 * 4 + 1))], seed_sum * 0.1875);
    EXPECT_EQ(g[ParamIndex(3 * (2 * 4 + 2))], seed_sum * 0.0625);
    EXPECT_EQ(g[ParamIndex(3 * (3 * 4 + 1))], seed_sum * 0.5625);
    EXPECT_EQ(g[ParamIndex(3 * (3 * 4 + 2))], seed_sum * 0.1875);
    EXPECT_EQ(g.count_nonzero(), 4u);
    // Lane-wise derivative of the shared parameter.
    const V d = derivative<V>(ParamIndex(3 * (3 * 4 + 1)));
    for (int l = 0; l < W; ++l) EXPECT_EQ(d[l], 0.5625f * seeds[l]);
}

// The packet scatter adds three leaves of consecutive parameters as one block per lane, sums
// lanes that share a parameter in registers, and adds lane by lane otherwise: each way the
// buffer holds exactly the lane sums. Small integer adjoints make every sum exact, whatever the
// order of the adds.
TYPED_TEST(AdPacket, ScatterEqualsLaneSumsForEveryLaneLayout) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    const std::vector<float> values(3 * W + 16, 1.f);
    // The first parameter of each lane's triple, -1 for a lane that reads none.
    const std::pair<const char*, int (*)(int)> layouts[] = {
        {"distinct", [](int l) { return 3 * l; }},
        {"pairs share", [](int l) { return 3 * (l / 2); }},
        {"all share", [](int) { return 9; }},
        {"overlapping", [](int l) { return l; }},
        {"odd lanes none", [](int l) { return l % 2 ? -1 : 3 * l; }},
        {"odd lanes none, even share", [](int l) { return l % 2 ? -1 : 9; }},
    };
    float seeds[16];
    for (int l = 0; l < W; ++l) seeds[l] = float(l + 1);
    for (const auto& [name, first] : layouts) {
        index_of<V> offset{};
        mask_of<V> active{};
        for (int l = 0; l < W; ++l) {
            offset[l] = std::max(first(l), 0);
            active[l] = first(l) >= 0 ? -1 : 0;
        }
        // A single leaf before and after the triple: the scatter must not fold it into a block.
        begin_path<T>();
        const T before = gather_param<T>(values.data(), offset + 2, 0, active);
        const Vec3<T> v = gather_param_vec3<T>(values.data(), offset, 0, active);
        const T after = gather_param<T>(values.data(), offset + 3, 0, active);
        const T out = before * 16.f + dot(v, Vec3<T>(T(1.f), T(2.f), T(4.f))) + after * 8.f;
        GradientBuffer g(values.size());
        backward(out, from_lanes<T>(seeds), g);
        std::vector<double> expected(values.size());
        for (int l = 0; l < W; ++l) {
            if (first(l) < 0) continue;
            for (const auto& [k, w] : {std::pair{2, 16}, {0, 1}, {1, 2}, {2, 4}, {3, 8}})
                expected[std::size_t(first(l) + k)] += double(seeds[l]) * w;
        }
        for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(g[ParamIndex(i)], expected[i]) << name << " " << i;
    }
}

// Even lanes on, odd lanes off: x[l] = on_x(l) or off_x.
template <class F>
void alternate_lanes(int W, bool* on, float* x, F on_x, float off_x) {
    for (int l = 0; l < W; ++l) {
        on[l] = l % 2 == 0;
        x[l] = on[l] ? on_x(l) : off_x;
    }
}

// Lanes with NaN/inf values and a zero (masked) seed contribute exactly nothing.
TYPED_TEST(AdPacket, MaskedNanLanesScatterNothing) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    float xs[16];
    bool on[16];
    alternate_lanes(
        W, on, xs, [](int l) { return float(l + 1); }, 0.f);  // off lanes: 1/x = inf, sqrt'(0) guarded
    begin_path<T>();
    const T x = param(from_lanes<T>(xs).val, ParamIndex(0));
    const T inv = 1.f / x;
    const T y = select(x > 0.f, inv * inv, x) + sqrt(x) * 0.f;
    GradientBuffer g(1);
    backward(y, T(1.f), mask_from_lanes<T>(on), g);
    double expect = 0;
    for (int l = 0; l < W; ++l) {
        if (on[l]) expect += double(-2.f / (xs[l] * xs[l] * xs[l]));
    }
    EXPECT_NEAR(g[0], expect, 1e-6 * std::abs(expect));
    const V d = derivative<V>(0);
    for (int l = 0; l < W; ++l) {
        if (!on[l]) {
            EXPECT_EQ(d[l], 0.f) << l;
        }
    }
    EXPECT_TRUE(std::isfinite(g[0]));
}

// Vector records (normalize, cross, barycentric) whose off lanes have NaN partials (from an
// infinite input) add exactly nothing there: the live lanes get the scalar tape's gradient.
TYPED_TEST(AdPacket, MaskedNanLanesOfVectorRecordsScatterNothing) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    float xs[16];
    bool on[16];
    alternate_lanes(
        W, on, xs, [](int l) { return 0.5f * float(l + 1); }, INFINITY);
    auto f = [](const auto& x) {
        using S = std::decay_t<decltype(x)>;
        const Vec3<S> v(x, S(1.f), S(2.f));
        const Vec3<S> n = normalize(v), c = cross(n, Vec3<S>(0.2f, 0.f, 1.f));
        const Vec3<S> p = barycentric(v, n, c, splat<value_t<S>>(0.25f), splat<value_t<S>>(0.5f));
        return n.x + c.y * 2.f + p.z * 3.f;
    };
    begin_path<T>();
    const T y = f(param(from_lanes<T>(xs).val, ParamIndex(0)));
    GradientBuffer g(1);
    backward(y, T(1.f), mask_from_lanes<T>(on), g);
    double expect = 0;
    for (int l = 0; l < W; ++l) {
        if (!on[l]) continue;
        begin_path<Real>();
        backward(f(param(xs[l], ParamIndex(0))), 1.f);
        expect += double(derivative<float>(0));
    }
    EXPECT_TRUE(std::isfinite(g[0]));
    EXPECT_NEAR(g[0], expect, 1e-6 * std::abs(expect));
    EXPECT_NE(expect, 0.0);
}

// The masked hardware gather of gather_param equals the per-lane loads and reads nothing in
// inactive lanes (their offsets point far outside the array); lane_bits is one bit per lane.
TYPED_TEST(AdPacket, MaskedGatherReadsActiveLanesOnly) {
    using V = TypeParam;
    constexpr int W = lanes_v<V>;
    const std::vector<float> values = {0.5f, -1.f, 2.f, 7.f, 3.25f, -0.125f};
    index_of<V> offset{};
    mask_of<V> active{};
    unsigned expect_bits = 0;
    for (int l = 0; l < W; ++l) {
        const bool on = l % 3 != 1;
        offset[l] = on ? (5 * l + 2) % 6 : 1 << 30;
        active[l] = on ? -1 : 0;
        expect_bits |= unsigned(on) << l;
    }
    EXPECT_EQ(lane_bits<W>(active), expect_bits);
    const V v = gather<V>(values.data(), offset, active);
    for (int l = 0; l < W; ++l) EXPECT_EQ(v[l], active[l] ? values[std::size_t(offset[l])] : 0.f) << l;
}

// gather_n<N> (N = 3: the vertex read of gather_param_vec3; N = 2: a uv pair) equals N masked
// gathers, with every lane active (the transposing load) and with some inactive (their offsets
// point far outside). The last lane reads the array's last N floats: a load of more than N would
// read past its end.
template <int N, class V>
void expect_gather_n_equals_gathers() {
    constexpr int W = lanes_v<V>;
    std::vector<float> values(N * 20);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.5f * float(i) - 7.f;
    for (const bool all_on : {true, false}) {
        index_of<V> offset{};
        mask_of<V> active{};
        for (int l = 0; l < W; ++l) {
            const bool on = all_on || l % 3 != 1;
            offset[l] = on ? N * (l == W - 1 ? 19 : (7 * l + 5) % 20) : 1 << 30;
            active[l] = on ? -1 : 0;
        }
        V c[N];
        gather_n<N>(values.data(), offset, active, c);
        for (int l = 0; l < W; ++l)
            for (int k = 0; k < N; ++k)
                EXPECT_EQ(c[k][l], active[l] ? values[std::size_t(offset[l] + k)] : 0.f) << N << " " << l << " " << k;
    }
}
TYPED_TEST(AdPacket, GatherNEqualsNGathers) {
    expect_gather_n_equals_gathers<2, TypeParam>();
    expect_gather_n_equals_gathers<3, TypeParam>();
}

// Packet gather_param_vec3: lane l is the scalar read of lane l (values, leaf parameters,
// derivatives), with every lane active and with some inactive (constant zeros, no parameter).
TYPED_TEST(AdPacket, GatherParamVec3LanesEqualScalar) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    const std::vector<float> params = make_params();
    for (const bool all_on : {true, false}) {
        index_of<V> offset{};
        mask_of<V> active{};
        for (int l = 0; l < W; ++l) {
            offset[l] = 3 * ((5 * l + 2) % 30);
            active[l] = all_on || l % 4 != 3 ? -1 : 0;
        }
        begin_path<T>();
        const Vec3<T> v = gather_param_vec3<T>(params.data(), offset, 0, active);
        EXPECT_EQ(Tape<V>::local().leaf_count(), 3u);
        backward(v.x * v.y + v.z * v.z * 3.f, T(1.f));
        for (int l = 0; l < W; ++l) {
            begin_path<Real>();
            const Vec3<Real> s = gather_param_vec3<Real>(params.data(), offset[l], 0, active[l] != 0);
            backward(s.x * s.y + s.z * s.z * 3.f, 1.f);
            for (int k = 0; k < 3; ++k) {
                EXPECT_EQ(v[k].val[l], s[k].val) << l << " " << k;
                const ParamIndex p = ParamIndex(offset[l] + k);
                EXPECT_EQ(derivative<V>(p)[l], active[l] ? derivative<float>(p) : 0.f) << l << " " << k;
            }
        }
    }
}

// An inactive lane of a leaf record names no parameter (its first parameter is -1), even where
// its adjoints are not zero: derivative(), for_each_adjoint() and scatter() must not read it as
// the parameters -1 + 1 and -1 + 2, which here no lane reads.
TYPED_TEST(AdPacket, InactiveLanesOfALeafRecordNameNoParameter) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    const std::vector<float> params = make_params();
    index_of<V> offset{};
    mask_of<V> active{};
    for (int l = 0; l < W; ++l) {
        offset[l] = 3 + 3 * l;
        active[l] = l % 2 ? 0 : -1;
    }
    begin_path<T>();
    const Vec3<T> v = gather_param_vec3<T>(params.data(), offset, 0, active);
    const T out = v.x + v.y * 2.f + v.z * 3.f;  // adjoints 1, 2, 3 in every lane
    GradientBuffer g(params.size());
    backward(out, T(1.f), g);
    for (int l = 0; l < W; ++l)
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(derivative<V>(ParamIndex(k))[l], 0.f) << l << " " << k;
            EXPECT_EQ(derivative<V>(ParamIndex(offset[l] + k))[l], active[l] ? float(k + 1) : 0.f) << l << " " << k;
        }
    Tape<V>::local().for_each_adjoint(
        [](ParamIndex p, float) { EXPECT_GE(p, 3u) << "a lane without parameter named " << p; });
    for (int k = 0; k < 3; ++k) EXPECT_EQ(g[ParamIndex(k)], 0.0) << k;
}

// param_vec3: one record of three leaves that gives, lane by lane, the values and derivatives
// of three param() calls; kNoParam gives constants and records nothing.
TYPED_TEST(AdPacket, ParamVec3EqualsThreeParams) {
    using V = TypeParam;
    using T = Var<V>;
    constexpr int W = lanes_v<V>;
    const float rgb[3] = {10.f, 9.f, 8.f};
    const ParamIndex base = 40;
    auto f = [](const auto& c) { return c.x * c.y + c.z * c.z * 3.f; };
    begin_path<T>();
    const Vec3<T> v = param_vec3<T>(rgb, base);
    EXPECT_EQ(Tape<V>::local().leaf_count(), 3u);
    backward(f(v), T(1.f));
    V dv[3];
    for (int k = 0; k < 3; ++k) dv[k] = derivative<V>(base + ParamIndex(k));
    begin_path<Real>();
    const Vec3<Real> s(param(rgb[0], base), param(rgb[1], base + 1), param(rgb[2], base + 2));
    backward(f(s), 1.f);
    float ds[3];
    for (int k = 0; k < 3; ++k) ds[k] = derivative<float>(base + ParamIndex(k));
    EXPECT_EQ(ds[2], 48.f);  // d/dz of 3z² at z = 8
    begin_path<Real>();
    const Vec3<Real> scalar = param_vec3<Real>(rgb, base);
    backward(f(scalar), 1.f);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(derivative<float>(base + ParamIndex(k)), ds[k]) << k;
        for (int l = 0; l < W; ++l) {
            EXPECT_EQ(v[k].val[l], rgb[k]);
            EXPECT_EQ(dv[k][l], ds[k]) << k << " " << l;
        }
    }
    begin_path<T>();
    const Vec3<T> constant = param_vec3<T>(rgb, kNoParam);
    EXPECT_EQ(Tape<V>::local().size(), 0u);
    EXPECT_FALSE(constant.x.active() || constant.y.active() || constant.z.active());
    EXPECT_EQ(param_vec3<float>(rgb, base).z, 8.f);
}

}  // namespace
}  // namespace psdr::ad
