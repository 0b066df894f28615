// The fused taped operations: dot, length, fma, geometry_term (of two points, and of a point and a
// triangle's material point), pinhole_term and bilinear with active uv record one node per
// scalar result with edges carrying the exact local partials; cross, normalize, barycentric,
// area_normal and bilinear at fixed uv one vector record with the partials its three results
// share. Each is checked (1) against central differences of a double reference (h = 1e-6,
// tolerance 2e-5 relative, as test_ops.cpp), (2) against the unfused composition of primitive
// taped operations written out below (values bit-identical, gradients within 8 float ulp of the
// largest gradient component: only the rounding of the partials differs), and (3) for its tape
// size (nodes and edges).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include <psdr/ad/ad.h>
#include "ad_test_util.h"

namespace psdr::ad {
namespace {

constexpr double kH = 1e-6;
constexpr double kTol = 2e-5;

// ---- unfused references on primitive Var operations (the pre-fusion implementations)
Real dot_u(const Vec3<Real>& a, const Vec3<Real>& b) { return fma(a.x, b.x, fma(a.y, b.y, a.z * b.z)); }
Vec3<Real> cross_u(const Vec3<Real>& a, const Vec3<Real>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Real length_u(const Vec3<Real>& v) { return sqrt(dot_u(v, v)); }
Vec3<Real> normalize_u(const Vec3<Real>& v) {
    const Real l2 = dot_u(v, v);
    const Real inv = select(l2 > Real(FLT_MIN), Real(1.f) / sqrt(l2), Real(0.f));
    return {v.x * inv, v.y * inv, v.z * inv};
}
Real gterm_u(const Vec3<Real>& x, const Vec3<Real>& nx, const Vec3<Real>& y, const Vec3<Real>& ny) {
    const Vec3<Real> d = y - x;
    const Real r2 = dot_u(d, d);
    const Real num = abs(dot_u(nx, d)) * abs(dot_u(ny, d));
    return select(r2 > 0.f, num / (r2 * r2), Real(0.f));
}
Vec3<Real> barycentric_u(const Vec3<Real>& v0, const Vec3<Real>& v1, const Vec3<Real>& v2, float b1, float b2) {
    return v0 * Real(1.f - b1 - b2) + v1 * Real(b1) + v2 * Real(b2);
}
Vec3<Real> area_normal_u(const Vec3<Real>& v0, const Vec3<Real>& v1, const Vec3<Real>& v2) {
    return cross_u(v1 - v0, v2 - v0);
}
Vec3<Real> bilinear_u(const TextureRef& tex, const Vec2<Real>& uv) {
    const Real s = uv.x * float(tex.width) - 0.5f, t = uv.y * float(tex.height) - 0.5f;
    const float s0 = std::floor(s.val), t0 = std::floor(t.val);
    const Real fx = s - s0, fy = t - t0;
    const int x0 = detail::wrap_index(s0, tex.width), y0 = detail::wrap_index(t0, tex.height);
    const int x1 = x0 + 1 == tex.width ? 0 : x0 + 1, y1 = y0 + 1 == tex.height ? 0 : y0 + 1;
    const int k00 = 3 * (y0 * tex.width + x0), k10 = 3 * (y0 * tex.width + x1);
    const int k01 = 3 * (y1 * tex.width + x0), k11 = 3 * (y1 * tex.width + x1);
    const Real gx = 1.f - fx, gy = 1.f - fy;
    const Real w00 = gx * gy, w10 = fx * gy, w01 = gx * fy, w11 = fx * fy;
    Vec3<Real> r;
    for (int c = 0; c < 3; ++c) {
        const Real t00 = gather_param<Real>(tex.texels, k00 + c, tex.base);
        const Real t10 = gather_param<Real>(tex.texels, k10 + c, tex.base);
        const Real t01 = gather_param<Real>(tex.texels, k01 + c, tex.base);
        const Real t11 = gather_param<Real>(tex.texels, k11 + c, tex.base);
        r[c] = t11 * w11 + (t01 * w01 + (t10 * w10 + t00 * w00));
    }
    return r;
}

Vec3<Real> v3(const std::vector<Real>& in, int k) { return {in[k], in[k + 1], in[k + 2]}; }

using Fn = std::function<std::vector<Real>(const std::vector<Real>&)>;

// Fused vs unfused: values bit-identical (unless `values_exact` is false), gradients within
// 8 ulp of the row's largest entry.
void expect_same_as_unfused(const Fn& fused, const Fn& unfused, const std::vector<float>& x, bool values_exact = true) {
    std::vector<float> vf, vu;
    const test::Matrix Jf = test::ad_jacobian(fused, x, &vf), Ju = test::ad_jacobian(unfused, x, &vu);
    ASSERT_EQ(Jf.size(), Ju.size());
    for (std::size_t j = 0; j < Jf.size(); ++j) {
        if (values_exact) EXPECT_EQ(vf[j], vu[j]) << "output " << j;
        else
            EXPECT_NEAR(vf[j], vu[j], 1e-6 * std::max(1.f, std::abs(vu[j])));
        double scale = 0;
        for (double g : Ju[j]) scale = std::max(scale, std::abs(g));
        const double ulp = std::ldexp(1.0, std::ilogb(std::max(scale, 1e-30)) - 23);
        for (std::size_t i = 0; i < Jf[j].size(); ++i)
            EXPECT_LE(std::abs(Jf[j][i] - Ju[j][i]), 8 * ulp) << "d out" << j << " / d in" << i;
    }
}

const std::vector<float> kAB = {0.3f, -1.2f, 0.7f, 2.f, 0.5f, -0.4f};

TEST(AdFused, DotCrossLengthNormalizeMatchFiniteDifferencesAndUnfused) {
    const Fn fused = [](const std::vector<Real>& in) {
        const Vec3<Real> a = v3(in, 0), b = v3(in, 3), c = cross(a, b), n = normalize(a);
        return std::vector{dot(a, b), dot(a, a), c.x, c.y, c.z, length(b), n.x, n.y, n.z, fma(a.x, b.y, a.z)};
    };
    const Fn unfused = [](const std::vector<Real>& in) {
        const Vec3<Real> a = v3(in, 0), b = v3(in, 3), c = cross_u(a, b), n = normalize_u(a);
        return std::vector{dot_u(a, b), dot_u(a, a),    c.x, c.y, c.z, length_u(b), n.x, n.y,
                           n.z,         a.x * b.y + a.z};  // fma rounds once: value compared with a tolerance
    };
    auto F = test::fd_jacobian(
        [](const std::vector<double>& in) {
            const double a[3] = {in[0], in[1], in[2]}, b[3] = {in[3], in[4], in[5]};
            const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            return std::vector<double>{a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
                                       a[0] * a[0] + a[1] * a[1] + a[2] * a[2],
                                       a[1] * b[2] - a[2] * b[1],
                                       a[2] * b[0] - a[0] * b[2],
                                       a[0] * b[1] - a[1] * b[0],
                                       std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]),
                                       a[0] / la,
                                       a[1] / la,
                                       a[2] / la,
                                       a[0] * b[1] + a[2]};
        },
        kAB, kH);
    EXPECT_LE(test::max_rel_error(test::ad_jacobian(fused, kAB), F), kTol);
    expect_same_as_unfused(fused, unfused, kAB, /*values_exact=*/false);
    // Without the fma output the values are bit-identical.
    const Fn fused9 = [&](const std::vector<Real>& in) {
        auto r = fused(in);
        r.pop_back();
        return r;
    };
    const Fn unfused9 = [&](const std::vector<Real>& in) {
        auto r = unfused(in);
        r.pop_back();
        return r;
    };
    expect_same_as_unfused(fused9, unfused9, kAB);
}

TEST(AdFused, TapeSizes) {
    auto& tape = Tape<float>::local();
    begin_path<Real>();
    const Vec3<Real> a(param(0.3f, 0), param(-1.2f, 1), param(0.7f, 2));
    const Vec3<Real> b(param(2.f, 3), Real(0.5f), param(-0.4f, 5));  // b.y constant
    EXPECT_EQ(tape.leaf_count(), 5u);
    EXPECT_EQ(tape.node_count(), 0u);
    // Edges to constant components (b.y) are kept at fixed positions, pointing at the sink.
    (void)dot(a, b);  // one node, 6 edges
    EXPECT_EQ(tape.node_count(), 1u);
    EXPECT_EQ(tape.edge_count(), 6u);
    // Vector records: three output slots, one entry per parent component (or per partial).
    (void)cross(a, b);  // 6 links, partials a and b
    EXPECT_EQ(tape.node_count(), 4u);
    EXPECT_EQ(tape.edge_count(), 12u);
    (void)normalize(a);  // 3 links, partials n and 1/|a|
    EXPECT_EQ(tape.node_count(), 7u);
    EXPECT_EQ(tape.edge_count(), 16u);
    (void)length(a);
    EXPECT_EQ(tape.node_count(), 8u);
    EXPECT_EQ(tape.edge_count(), 19u);
    const Vec3<Real> c(0.f, 0.f, 1.f);
    (void)geometry_term(a, c, b, c);  // one node x 12 edges, those to the normals in the sink
    EXPECT_EQ(tape.node_count(), 9u);
    EXPECT_EQ(tape.edge_count(), 31u);
    (void)barycentric(a, c, b, 0.2f, 0.3f);  // 9 links (those of c in the sink), 3 weights
    EXPECT_EQ(tape.node_count(), 12u);
    EXPECT_EQ(tape.edge_count(), 40u);
    (void)area_normal(a, c, b);  // 9 links, partials e1 and e2
    EXPECT_EQ(tape.node_count(), 15u);
    EXPECT_EQ(tape.edge_count(), 49u);
    (void)geometry_term(a, c, b, c, a, 0.2f, 0.3f);  // one node x 15 edges (x, nx, v0, v1, v2)
    EXPECT_EQ(tape.node_count(), 16u);
    EXPECT_EQ(tape.edge_count(), 64u);
    // A wholly constant operand gets no edges: dot with a constant vector, binary operations.
    (void)dot(a, c);
    (void)dot(c, b);
    EXPECT_EQ(tape.node_count(), 18u);
    EXPECT_EQ(tape.edge_count(), 70u);
    (void)(a.x * 2.f);
    (void)(3.f / a.y);
    (void)(c.x - b.z);
    EXPECT_EQ(tape.node_count(), 21u);
    EXPECT_EQ(tape.edge_count(), 73u);
    // All-constant operands: nothing.
    (void)dot(c, c);
    (void)cross(c, c);
    (void)normalize(c);
    (void)geometry_term(c, c, Vec3<Real>(1.f, 2.f, 3.f), c);
    (void)barycentric(c, c, c, 0.2f, 0.3f);
    (void)area_normal(c, Vec3<Real>(1.f, 0.f, 0.f), Vec3<Real>(0.f, 1.f, 0.f));
    (void)geometry_term(c, c, c, Vec3<Real>(1.f, 0.f, 0.f), Vec3<Real>(0.f, 1.f, 0.f), 0.2f, 0.3f);
    EXPECT_EQ(tape.node_count(), 21u);
    EXPECT_EQ(tape.edge_count(), 73u);
    EXPECT_EQ(tape.size(), 26u);  // 21 nodes + 5 leaves
}

TEST(AdFused, NormalizeEdgeCasesMatchUnfused) {
    for (float s : {1e-15f, 1e-3f, 40.f}) {
        const std::vector<float> x = {3 * s, -4 * s, 12 * s};
        const Fn f = [](const std::vector<Real>& in) {
            const Vec3<Real> n = normalize(v3(in, 0));
            return std::vector{n.x, n.y, n.z};
        };
        const Fn u = [](const std::vector<Real>& in) {
            const Vec3<Real> n = normalize_u(v3(in, 0));
            return std::vector{n.x, n.y, n.z};
        };
        expect_same_as_unfused(f, u, x);
    }
}

TEST(AdFused, GeometryTermMatchesFiniteDifferencesAndUnfused) {
    const std::vector<std::vector<float>> points = {
        {0.1f, -0.2f, 0.f, 0.f, 0.28f, 0.96f, 0.5f, 0.3f, 1.7f, 0.6f, 0.f, -0.8f},
        {0.1f, -0.2f, 0.f, 0.f, -0.28f, -0.96f, 0.5f, 0.3f, 1.7f, 0.6f, 0.f, 0.8f},  // negative cosines
        {1.f, 2.f, 3.f, 0.f, 0.f, 1.f, 4.f, -2.f, 3.5f, 0.36f, 0.48f, -0.8f},
    };
    const Fn f = [](const std::vector<Real>& in) {
        return std::vector{geometry_term(v3(in, 0), v3(in, 3), v3(in, 6), v3(in, 9))};
    };
    const Fn u = [](const std::vector<Real>& in) {
        return std::vector{gterm_u(v3(in, 0), v3(in, 3), v3(in, 6), v3(in, 9))};
    };
    for (const auto& x : points) {
        auto F = test::fd_jacobian(
            [](const std::vector<double>& in) {
                double d[3], r2 = 0, A = 0, B = 0;
                for (int k = 0; k < 3; ++k) {
                    d[k] = in[6 + k] - in[k];
                    r2 += d[k] * d[k];
                    A += in[3 + k] * d[k];
                    B += in[9 + k] * d[k];
                }
                return std::vector<double>{std::abs(A) * std::abs(B) / (r2 * r2)};
            },
            x, kH);
        EXPECT_LE(test::max_rel_error(test::ad_jacobian(f, x), F), kTol);
        expect_same_as_unfused(f, u, x);
    }
    // Perpendicular normal (A = 0: the abs subgradient 0) and coincident points.
    expect_same_as_unfused(f, u, {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 0.f, 2.f, 0.f, 0.f, -1.f});
    expect_same_as_unfused(f, u, {1.f, 1.f, 1.f, 0.f, 0.f, 1.f, 1.f, 1.f, 1.f, 0.f, 0.f, -1.f});
}

TEST(AdFused, TrianglePointAndAreaNormalMatchFiniteDifferencesAndUnfused) {
    const std::vector<std::vector<float>> triangles = {
        {0.1f, -0.2f, 0.3f, 1.2f, 0.1f, -0.4f, -0.3f, 0.9f, 0.5f},
        {1e3f, 2e3f, -5e2f, 1e3f + 0.5f, 2e3f, -5e2f, 1e3f, 2e3f + 0.25f, -5e2f + 0.125f},  // small, far away
        {0.f, 0.f, 0.f, 1.f, 1.f, 1.f, 2.f, 2.f, 2.f},  // degenerate: zero area normal
    };
    for (auto [b1, b2] : {std::pair{0.2f, 0.3f}, {0.f, 1.f}, {0.7f, 0.05f}}) {
        const Fn f = [=](const std::vector<Real>& in) {
            const Vec3<Real> p = barycentric(v3(in, 0), v3(in, 3), v3(in, 6), b1, b2);
            const Vec3<Real> n = area_normal(v3(in, 0), v3(in, 3), v3(in, 6));
            return std::vector{p.x, p.y, p.z, n.x, n.y, n.z};
        };
        const Fn u = [=](const std::vector<Real>& in) {
            const Vec3<Real> p = barycentric_u(v3(in, 0), v3(in, 3), v3(in, 6), b1, b2);
            const Vec3<Real> n = area_normal_u(v3(in, 0), v3(in, 3), v3(in, 6));
            return std::vector{p.x, p.y, p.z, n.x, n.y, n.z};
        };
        for (const auto& x : triangles) {
            auto F = test::fd_jacobian(
                [=](const std::vector<double>& in) {
                    std::vector<double> r(6);
                    double e1[3], e2[3];
                    for (int k = 0; k < 3; ++k) {
                        r[k] = in[k] * (1.0 - b1 - b2) + in[3 + k] * b1 + in[6 + k] * b2;
                        e1[k] = in[3 + k] - in[k];
                        e2[k] = in[6 + k] - in[k];
                    }
                    r[3] = e1[1] * e2[2] - e1[2] * e2[1];
                    r[4] = e1[2] * e2[0] - e1[0] * e2[2];
                    r[5] = e1[0] * e2[1] - e1[1] * e2[0];
                    return r;
                },
                x, kH);
            EXPECT_LE(test::max_rel_error(test::ad_jacobian(f, x), F), kTol);
            expect_same_as_unfused(f, u, x);
        }
    }
}

// G(x, y)·|ny| of a triangle's material point y: central differences of a double reference, and
// the composition geometry_term(x, nx, barycentric(...), area_normal(...)) of fused nodes (values
// bit-identical, gradients within 8 ulp of the largest entry).
TEST(AdFused, TriangleGeometryTermMatchesFiniteDifferencesAndComposition) {
    const std::vector<std::vector<float>> inputs = {
        // x, nx, v0, v1, v2
        {0.1f, -0.2f, 0.f, 0.f, 0.28f, 0.96f, -0.25f, -0.25f, 2.f, -0.25f, 0.25f, 2.1f, 0.3f, -0.2f, 1.9f},
        {0.4f, 0.1f, 0.2f, 0.6f, 0.f, -0.8f, 1.f, 2.f, -1.f, 1.5f, 2.f, -1.2f, 1.f, 2.5f, -0.8f},  // back side
        {0.f, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 1.f, 0.f, 1.f, 1.f},               // parallel planes
    };
    for (auto [b1, b2] : {std::pair{0.2f, 0.3f}, {0.f, 1.f}, {0.6f, 0.1f}}) {
        const Fn f = [=](const std::vector<Real>& in) {
            return std::vector{geometry_term(v3(in, 0), v3(in, 3), v3(in, 6), v3(in, 9), v3(in, 12), b1, b2)};
        };
        const Fn composed = [=](const std::vector<Real>& in) {
            const Vec3<Real> v0 = v3(in, 6), v1 = v3(in, 9), v2 = v3(in, 12);
            return std::vector{
                geometry_term(v3(in, 0), v3(in, 3), barycentric(v0, v1, v2, b1, b2), area_normal(v0, v1, v2))};
        };
        for (const auto& x : inputs) {
            auto F = test::fd_jacobian(
                [=](const std::vector<double>& in) {
                    double e1[3], e2[3], d[3], r2 = 0, A = 0;
                    for (int k = 0; k < 3; ++k) {
                        e1[k] = in[9 + k] - in[6 + k];
                        e2[k] = in[12 + k] - in[6 + k];
                        d[k] = in[6 + k] * (1.0 - b1 - b2) + in[9 + k] * b1 + in[12 + k] * b2 - in[k];
                        r2 += d[k] * d[k];
                        A += in[3 + k] * d[k];
                    }
                    const double ny[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                          e1[0] * e2[1] - e1[1] * e2[0]};
                    const double B = ny[0] * d[0] + ny[1] * d[1] + ny[2] * d[2];
                    return std::vector<double>{std::abs(A) * std::abs(B) / (r2 * r2)};
                },
                x, kH);
            EXPECT_LE(test::max_rel_error(test::ad_jacobian(f, x), F), kTol);
            expect_same_as_unfused(f, composed, x);
        }
    }
    // Coincident points: 0 with zero derivative.
    const Fn f = [](const std::vector<Real>& in) {
        return std::vector{geometry_term(v3(in, 0), v3(in, 3), v3(in, 6), v3(in, 9), v3(in, 12), 0.f, 0.f)};
    };
    std::vector<float> vals;
    for (const auto& row :
         test::ad_jacobian(f, {1.f, 2.f, 3.f, 0.f, 0.f, 1.f, 1.f, 2.f, 3.f, 2.f, 2.f, 3.f, 1.f, 3.f, 3.f}, &vals))
        for (double g : row) EXPECT_EQ(g, 0.0);
    EXPECT_EQ(vals[0], 0.f);
}

// |n·(e − x)| / (f·(x − e))³: central differences of a double reference, the expression written
// with primitive taped operations (values bit-identical, gradients within 8 ulp), tape size.
TEST(AdFused, PinholeTermMatchesFiniteDifferencesAndUnfused) {
    const glm::vec3 eye(0.3f, -0.2f, 4.f), forward(0.f, 0.28f, -0.96f);
    const Fn f = [&](const std::vector<Real>& in) {
        return std::vector{pinhole_term(v3(in, 0), v3(in, 3), eye, forward)};
    };
    const Fn u = [&](const std::vector<Real>& in) {
        const Vec3<Real> t = Vec3<Real>(eye) - v3(in, 0);
        const Real depth = -dot_u(Vec3<Real>(forward), t);
        return std::vector{abs(dot_u(v3(in, 3), t)) / (depth * depth * depth)};
    };
    const std::vector<std::vector<float>> inputs = {
        {0.1f, 0.5f, 0.2f, 0.f, 0.6f, 0.8f},
        {-0.7f, 0.4f, -1.f, 0.36f, -0.48f, -0.8f},  // facing away: |n·t|
        {1.2f, -0.3f, 0.9f, 2.f, 0.5f, 1.f},        // an area normal (scales the factor)
    };
    for (const auto& x : inputs) {
        auto F = test::fd_jacobian(
            [&](const std::vector<double>& in) {
                double t[3], A = 0, D = 0;
                for (int k = 0; k < 3; ++k) {
                    t[k] = double(eye[k]) - in[k];
                    A += in[3 + k] * t[k];
                    D -= double(forward[k]) * t[k];
                }
                return std::vector<double>{std::abs(A) / (D * D * D)};
            },
            x, kH);
        EXPECT_LE(test::max_rel_error(test::ad_jacobian(f, x), F), kTol);
        expect_same_as_unfused(f, u, x);
    }
    expect_same_as_unfused(f, u, {0.f, 0.f, 0.f, 1.f, 0.f, 0.f});  // n ⊥ t: the abs subgradient 0
    begin_path<Real>();
    (void)pinhole_term(Vec3<Real>(param(0.1f, 0), param(0.5f, 1), param(0.2f, 2)), Vec3<Real>(0.f, 0.6f, 0.8f), eye,
                       forward);
    EXPECT_EQ(Tape<float>::local().node_count(), 1u);
    EXPECT_EQ(Tape<float>::local().edge_count(), 6u);  // those to the constant normal in the sink
}

TEST(AdFused, BilinearChannelsMatchUnfusedInTexelsAndUv) {
    const int W = 3, H = 5;
    std::vector<float> tex(3 * W * H);
    for (std::size_t i = 0; i < tex.size(); ++i) tex[i] = 0.1f + 0.8f * float((i * 37) % 101) / 101.f;
    for (auto [uu, vv] : {std::pair{0.37f, 0.61f}, {0.93f, 0.08f}, {1.21f, -0.33f}}) {
        std::vector<float> x = tex;
        x.push_back(uu);
        x.push_back(vv);
        const TextureRef ref{tex.data(), W, H, 0};
        const std::size_t n = tex.size();
        const Fn f = [&](const std::vector<Real>& in) {
            const Vec3<Real> c = bilinear(ref, Vec2<Real>(in[n], in[n + 1]));
            return std::vector{c.x, c.y, c.z};
        };
        const Fn u = [&](const std::vector<Real>& in) {
            const Vec3<Real> c = bilinear_u(ref, Vec2<Real>(in[n], in[n + 1]));
            return std::vector{c.x, c.y, c.z};
        };
        // The fused primal uses fma (one rounding), the unfused reference separate products.
        expect_same_as_unfused(f, u, x, /*values_exact=*/false);
        begin_path<Real>();
        const Vec3<Real> c = bilinear(ref, Vec2<Real>(param(uu, 0), param(vv, 1)));
        EXPECT_EQ(Tape<float>::local().node_count(), 3u);
        EXPECT_EQ(Tape<float>::local().edge_count(), 3u * 6u);  // 4 texels + u + v per channel
        (void)c;
        // At fixed uv (material-form lookups) one weighted record of the 4 texels, and the
        // texel gradients are the same as with active uv.
        const Fn fixed_uv = [&](const std::vector<Real>& in) {
            const Vec3<Real> c = bilinear(ref, Vec2<Real>(detach(in[n]), detach(in[n + 1])));
            EXPECT_EQ(Tape<float>::local().edge_count(), 12u);  // one weighted record: 12 texel links
            return std::vector{c.x, c.y, c.z};
        };
        std::vector<float> vu, vf;
        const test::Matrix Ju = test::ad_jacobian(f, x, &vu), Jf = test::ad_jacobian(fixed_uv, x, &vf);
        EXPECT_EQ(vu, vf);
        for (int j = 0; j < 3; ++j) {
            for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(Jf[j][i], Ju[j][i]);
            EXPECT_EQ(Jf[j][n], 0.0);
            EXPECT_EQ(Jf[j][n + 1], 0.0);
        }
    }
}

// A packet fused node equals the scalar one lane by lane (values and gradients bit-identical).
TEST(AdFused, PacketLanesEqualScalar) {
    using V = FloatP;
    constexpr int Wd = kWidth;
    float in[12][16];
    for (int k = 0; k < 12; ++k)
        for (int l = 0; l < Wd; ++l) in[k][l] = std::sin(float(7 * k + 3 * l + 1)) * (k % 3 == 2 ? 2.f : 1.f);
    auto build = [&](auto tag, int lane) {
        using T = decltype(tag);
        auto get = [&](int k) {
            if constexpr (std::is_same_v<T, Real>) return param(in[k][lane], ParamIndex(k));
            else {
                V v;
                for (int l = 0; l < Wd; ++l) v[l] = in[k][l];
                return param(v, ParamIndex(k));
            }
        };
        Vec3<T> a(get(0), get(1), get(2)), b(get(3), get(4), get(5)), c(get(6), get(7), get(8)),
            d(get(9), get(10), get(11));
        const Vec3<T> n = normalize(cross(a, b));
        auto weight = [&](int k) {  // detached barycentrics, one per lane
            if constexpr (std::is_same_v<T, Real>) return 0.3f * in[k][lane] * in[k][lane];
            else {
                V v;
                for (int l = 0; l < Wd; ++l) v[l] = 0.3f * in[k][l] * in[k][l];
                return v;
            }
        };
        const Vec3<T> p = barycentric(a, c, d, weight(1), weight(4)), m = area_normal(b, c, d);
        const Vec3<T> k(T(0.3f), T(-0.5f), T(0.2f));  // a constant side: edges to the other only
        return geometry_term(a, n, c, normalize(d)) * length(b) + dot(n, d) + dot(p, m) +
               geometry_term(p, n, b, c, d, weight(2), weight(5)) * 0.5f + dot(k, m) * 2.f +
               pinhole_term(p, m, glm::vec3(0.5f, -1.f, 6.f), glm::vec3(0.f, 0.f, -1.f));
    };
    begin_path<RealP>();
    const RealP p = build(RealP{}, 0);
    backward(p, RealP(1.f));
    V dp[12];
    for (int k = 0; k < 12; ++k) dp[k] = derivative<V>(ParamIndex(k));
    for (int l = 0; l < Wd; ++l) {
        begin_path<Real>();
        const Real s = build(Real{}, l);
        backward(s, 1.f);
        EXPECT_EQ(s.val, p.val[l]) << l;
        for (int k = 0; k < 12; ++k) EXPECT_EQ(derivative<float>(ParamIndex(k)), dp[k][l]) << l << "," << k;
    }
}

}  // namespace
}  // namespace psdr::ad
