// Tape mechanics: activity (constants are not recorded), detach, parameter leaves, growth, the
// one-parameter derivative, gradient buffers and their per-thread reduction (with oneTBB).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <psdr/ad/ad.h>

namespace psdr::ad {
namespace {

TEST(AdTape, ConstantsAreNotRecorded) {
    auto& tape = Tape<float>::local();
    tape.clear();
    Real c = 2.f;
    Real y = sqrt(c * c + 3.f) / exp(c) - pow(c, 1.5f);
    y = select(y > 0.f, y, -y);
    EXPECT_EQ(tape.size(), 0u);
    EXPECT_FALSE(y.active());
    // One active leaf: every op that touches it is recorded, constant sub-expressions are not.
    Real p = param(0.5f, 7);
    EXPECT_EQ(tape.size(), 1u);
    EXPECT_EQ(tape.leaf_count(), 1u);
    Real z = p * (c * c + 1.f);  // (c*c+1) is folded, the product is one node
    EXPECT_EQ(tape.size(), 2u);
    Real w = z + sqrt(c);
    EXPECT_EQ(tape.size(), 3u);
    EXPECT_TRUE(w.active());
    // Scalar select picks an operand: no node.
    Real s = select(w > 0.f, w, z);
    EXPECT_EQ(tape.size(), 3u);
    EXPECT_EQ(s.node, w.node);
}

TEST(AdTape, DetachStopsGradientsExactly) {
    auto& tape = Tape<float>::local();
    tape.clear();
    Real x = param(1.5f, 0), y = param(-0.5f, 1);
    // f = x*y + detach(x*x)*y: df/dx = y exactly (the detached x*x contributes nothing),
    // df/dy = x + x*x.
    Real f = x * y + detach(x * x) * y;
    backward(f, 1.f);
    EXPECT_EQ(derivative<float>(0), -0.5f);
    EXPECT_EQ(derivative<float>(1), 1.5f + 2.25f);
    // A fully detached output has no tape node and leaves every derivative at exactly 0.
    tape.clear();
    x = param(1.5f, 0);
    Real g = detach(exp(x) * x);
    EXPECT_FALSE(g.active());
    backward(g, 1.f);
    EXPECT_EQ(derivative<float>(0), 0.f);
    EXPECT_FLOAT_EQ(g.val, std::exp(1.5f) * 1.5f);
}

TEST(AdTape, RepeatedReadsOfOneParameterSum) {
    auto& tape = Tape<float>::local();
    tape.clear();
    Real a = param(3.f, 5), b = param(3.f, 5), c = param(2.f, 6);  // param 5 read twice
    Real f = a * b * c;                                            // = p5^2 p6
    GradientBuffer g(8);
    backward(f, 0.5f, g);
    // derivative() reads the seeded sweep: 0.5 * d f / d p.
    EXPECT_EQ(derivative<float>(5), 6.f);  // 0.5 * 2 p5 p6
    EXPECT_EQ(derivative<float>(6), 4.5f);
    EXPECT_EQ(g[5], 6.0);  // seeded with 0.5
    EXPECT_EQ(g[6], 4.5);
    EXPECT_EQ(g[0], 0.0);
    ASSERT_EQ(g.count_nonzero(), 2u);
    EXPECT_EQ(derivative<float>(4), 0.f);
}

// A vertex read as one record of three leaves equals three gather_param reads: values, leaf
// parameters, derivatives; constants (kNoParam, inactive) record nothing.
TEST(AdTape, GatherParamVec3IsThreeLeaves) {
    auto& tape = Tape<float>::local();
    const std::vector<float> values = {0.f, 1.5f, -2.f, 0.25f, 3.f, -1.f, 7.f};
    auto f = [](const Vec3<Real>& v) { return dot(v, v) * v.y + v.z; };
    float expect[3];
    tape.clear();
    const Vec3<Real> a(gather_param<Real>(values.data(), 2, 10), gather_param<Real>(values.data(), 3, 10),
                       gather_param<Real>(values.data(), 4, 10));
    backward(f(a), 1.f);
    for (int k = 0; k < 3; ++k) expect[k] = derivative<float>(ParamIndex(12 + k));

    tape.clear();
    const Vec3<Real> b = gather_param_vec3<Real>(values.data(), 2, 10);
    EXPECT_EQ(tape.leaf_count(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(b[k].val, values[std::size_t(2 + k)]);
    backward(f(b), 1.f);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(derivative<float>(ParamIndex(12 + k)), expect[k]) << k;
    EXPECT_EQ(derivative<float>(11), 0.f);
    EXPECT_EQ(derivative<float>(15), 0.f);

    tape.clear();
    const Vec3<Real> c = gather_param_vec3<Real>(values.data(), 4, kNoParam);
    const Vec3<Real> d = gather_param_vec3<Real>(values.data(), 1 << 30, 10, false);  // reads nothing
    EXPECT_EQ(tape.size(), 0u);
    EXPECT_EQ(c.z.val, 7.f);
    EXPECT_FALSE(c.x.active() || d.x.active() || d.y.active() || d.z.active());
    EXPECT_EQ(d.x.val + d.y.val + d.z.val, 0.f);
}

TEST(AdTape, SeedScalesAndAccumulatesAcrossPaths) {
    GradientBuffer g(2);
    for (int k = 1; k <= 4; ++k) {
        begin_path<Real>();
        Real x = param(float(k), 0);
        backward(x * x, float(k), g);  // adds k * 2k
    }
    EXPECT_EQ(g[0], 2.0 * (1 + 4 + 9 + 16));
    EXPECT_EQ(g[1], 0.0);
    g.clear();
    EXPECT_EQ(g[0], 0.0);
    EXPECT_EQ(g.count_nonzero(), 0u);
}

TEST(AdTape, GrowsPastInitialCapacity) {
    auto& tape = Tape<float>::local();
    tape.clear();
    // sum_k x_k * k over 5000 parameters and a long chain: > 15000 nodes.
    Real s = 0.f;
    for (int k = 0; k < 5000; ++k) s = s + param(1.f, ParamIndex(k)) * float(k);
    Real x = param(2.f, 5000);
    Real chain = x;
    for (int k = 0; k < 3000; ++k) chain = chain * 1.0001f;
    Real f = s + chain;
    EXPECT_GT(tape.size(), 13000u);
    GradientBuffer g(5001);
    backward(f, 1.f, g);
    for (int k = 0; k < 5000; k += 499) EXPECT_EQ(g[ParamIndex(k)], double(k));
    EXPECT_NEAR(g[5000], std::pow(1.0001, 3000), 1e-3);
}

TEST(AdTape, AdjointOfIntermediate) {
    auto& tape = Tape<float>::local();
    tape.clear();
    Real x = param(2.f, 0);
    Real u = x * x;
    Real f = u * 3.f + x;
    backward(f, 1.f);
    EXPECT_EQ(tape.adjoint(u.node), 3.f);
    EXPECT_EQ(tape.adjoint(x.node), 13.f);
    EXPECT_EQ(tape.adjoint(0), 0.f);
}

// Many paths in parallel, one buffer per worker, one reduction: equals the serial sum.
// adjoints_finite: false exactly when some parameter's adjoint overflowed or is NaN; masked packet
// lanes (zero seed) and kNoParam lanes do not count.
TEST(AdTape, AdjointsFiniteFlagsOverflowAndNaN) {
    const auto finiteAt = [](float x) {
        begin_path<Real>();
        const Real p = param(x, 0), q = param(2.f, 1);
        backward(q / p + q, Real(1.f));  // ∂/∂p = −q/p²: inf at p = 0
        return Tape<float>::local().adjoints_finite();
    };
    EXPECT_TRUE(finiteAt(0.5f));
    EXPECT_FALSE(finiteAt(0.f));
    EXPECT_FALSE(finiteAt(1e-30f));  // −2e60 overflows float
    EXPECT_FALSE(finiteAt(std::nanf("")));

    using V = PackF<4>;
    begin_path<Var<V>>();
    const Var<V> p = param(V{0.5f, 0.f, 1.f, 0.f}, PackI<4>{0, 0, 0, -1});
    const Var<V> y = 1.f / p;
    GradientBuffer g(1);
    backward(y, Var<V>(1.f), PackI<4>{-1, 0, -1, -1} != 0, g);
    EXPECT_TRUE(Tape<V>::local().adjoints_finite());  // lane 1 (p = 0) masked, lane 3 kNoParam
    backward(y, Var<V>(1.f));
    EXPECT_FALSE(Tape<V>::local().adjoints_finite());  // lane 1 live
}

TEST(AdTape, ThreadGradientsReduceMatchesSerial) {
    constexpr int kParams = 64, kPaths = 20000;
    auto path = [](int i, GradientBuffer& g) {
        begin_path<Real>();
        const ParamIndex a = ParamIndex(i % kParams), b = ParamIndex((i * 7 + 3) % kParams);
        Real x = param(0.5f + float(i % 5), a), y = param(1.f, b);
        backward(x * y + sqrt(x), 1.f, g);
    };
    GradientBuffer serial(kParams);
    for (int i = 0; i < kPaths; ++i) path(i, serial);

    ThreadGradients threads(std::size_t(tbb::this_task_arena::max_concurrency()), kParams);
    tbb::parallel_for(
        0, kPaths, [&](int i) { path(i, threads.local(std::size_t(tbb::this_task_arena::current_thread_index()))); });
    std::vector<double> total(kParams, -1.0);
    threads.reduce(total);
    for (int p = 0; p < kParams; ++p)
        EXPECT_NEAR(total[p], serial[ParamIndex(p)], 1e-9 * std::abs(serial[ParamIndex(p)]));
    // Buffers are cleared by the reduction.
    for (std::size_t t = 0; t < threads.slots(); ++t) EXPECT_EQ(threads.local(t).count_nonzero(), 0u);

    // The same with tbb::enumerable_thread_specific.
    tbb::enumerable_thread_specific<GradientBuffer> ets([] { return GradientBuffer(kParams); });
    tbb::parallel_for(0, kPaths, [&](int i) { path(i, ets.local()); });
    std::vector<double> total2(kParams, 0.0);
    for (const GradientBuffer& g : ets) g.accumulate_into(total2);
    for (int p = 0; p < kParams; ++p)
        EXPECT_NEAR(total2[p], serial[ParamIndex(p)], 1e-9 * std::abs(serial[ParamIndex(p)]));
}

}  // namespace
}  // namespace psdr::ad
