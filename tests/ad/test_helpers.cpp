// The differentiable helpers: bilinear texture lookup, Möller–Trumbore intersection and the
// geometry term, against central differences of double references and hand-derived gradients;
// the composites (diffuse shading with a texture, a differentiable hit point).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <psdr/ad/ad.h>
#include "ad_test_util.h"

namespace psdr::ad {
namespace {

// Central differences use h = 1e-6 on double references; tolerance 2e-5 relative (float AD).
constexpr double kH = 1e-6;
constexpr double kTol = 2e-5;

std::vector<float> make_texels(int w, int h) {
    std::vector<float> t(std::size_t(3 * w * h));
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.1f + 0.8f * float((i * 37) % 101) / 101.f;
    return t;
}

// Double reference of the lookup, in texel values and uv.
double bilinear_d(const std::vector<double>& tex, int w, int h, double u, double v, int c) {
    const double s = u * w - 0.5, t = v * h - 0.5;
    const double s0 = std::floor(s), t0 = std::floor(t);
    const double fx = s - s0, fy = t - t0;
    auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
    const int x0 = wrap(int(s0), w), y0 = wrap(int(t0), h), x1 = wrap(x0 + 1, w), y1 = wrap(y0 + 1, h);
    auto T = [&](int x, int y) { return tex[std::size_t(3 * (y * w + x) + c)]; };
    return (1 - fx) * (1 - fy) * T(x0, y0) + fx * (1 - fy) * T(x1, y0) + (1 - fx) * fy * T(x0, y1) +
           fx * fy * T(x1, y1);
}

TEST(AdTexture, HandDerivedWeightsAndWrap) {
    const int W = 4, H = 4;
    std::vector<float> tex = make_texels(W, H);
    const TextureRef ref{tex.data(), W, H, 100};
    // s = u W - 0.5 = 1.25, t = v H - 0.5 = 2.75: x0 = 1, fx = 0.25; y0 = 2, fy = 0.75.
    begin_path<Real>();
    const Vec2<Real> uv(1.75f / 4.f, 3.25f / 4.f);
    const Vec3<Real> c = bilinear(ref, uv);
    auto idx = [&](int x, int y, int ch) { return ParamIndex(100 + 3 * (y * W + x) + ch); };
    GradientBuffer g(200);
    backward(c.y, 1.f, g);  // green channel only
    EXPECT_EQ(g[idx(1, 2, 1)], 0.75 * 0.25);
    EXPECT_EQ(g[idx(2, 2, 1)], 0.25 * 0.25);
    EXPECT_EQ(g[idx(1, 3, 1)], 0.75 * 0.75);
    EXPECT_EQ(g[idx(2, 3, 1)], 0.25 * 0.75);
    EXPECT_EQ(g.count_nonzero(), 4u);  // red and blue texels get nothing
    const float* t = tex.data();
    auto T = [&](int x, int y, int ch) { return t[3 * (y * W + x) + ch]; };
    const float expect = 0.1875f * T(1, 2, 1) + 0.0625f * T(2, 2, 1) + 0.5625f * T(1, 3, 1) + 0.1875f * T(2, 3, 1);
    EXPECT_NEAR(c.y.val, expect, 1e-6f);

    // Near the top-left corner the footprint wraps to the last column and row.
    begin_path<Real>();
    const Vec3<Real> w = bilinear(ref, Vec2<Real>(0.05f, 0.02f));  // s = -0.3, t = -0.42
    GradientBuffer g2(200);
    backward(w.x, 1.f, g2);
    EXPECT_NEAR(g2[idx(3, 3, 0)], 0.3 * 0.42, 1e-6);
    EXPECT_NEAR(g2[idx(0, 3, 0)], 0.7 * 0.42, 1e-6);
    EXPECT_NEAR(g2[idx(3, 0, 0)], 0.3 * 0.58, 1e-6);
    EXPECT_NEAR(g2[idx(0, 0, 0)], 0.7 * 0.58, 1e-6);
}

TEST(AdTexture, CentralDifferencesInTexelsAndUv) {
    const int W = 3, H = 5;
    std::vector<float> tex = make_texels(W, H);
    for (auto [u, v] : {std::pair{0.37f, 0.61f}, {0.93f, 0.08f}, {1.21f, -0.33f}}) {
        std::vector<float> x = tex;
        x.push_back(u);
        x.push_back(v);
        auto J = test::ad_jacobian(
            [&](const std::vector<Real>& in) {
                std::vector<float> vals(tex.size());
                // Texels are parameters 0..3WH-1 (base 0); uv are the last two inputs.
                const TextureRef ref{tex.data(), W, H, 0};
                Vec2<Real> uv(in[tex.size()], in[tex.size() + 1]);
                Vec3<Real> c = bilinear(ref, uv);
                return std::vector{c.x, c.y, c.z};
            },
            x);
        auto F = test::fd_jacobian(
            [&](const std::vector<double>& in) {
                std::vector<double> t(in.begin(), in.begin() + long(tex.size()));
                const double uu = in[tex.size()], vv = in[tex.size() + 1];
                return std::vector{bilinear_d(t, W, H, uu, vv, 0), bilinear_d(t, W, H, uu, vv, 1),
                                   bilinear_d(t, W, H, uu, vv, 2)};
            },
            x, kH);
        EXPECT_LE(test::max_rel_error(J, F), kTol) << u << "," << v;
    }
}

TEST(AdTexture, ConstantTextureIsNotRecorded) {
    std::vector<float> tex = make_texels(2, 2);
    begin_path<Real>();
    const Vec3<Real> c = bilinear(TextureRef{tex.data(), 2, 2, kNoParam}, Vec2<Real>(0.3f, 0.4f));
    EXPECT_EQ(Tape<float>::local().size(), 0u);
    EXPECT_FALSE(c.x.active());
    const Vec3<float> f = bilinear(TextureRef{tex.data(), 2, 2, kNoParam}, Vec2<float>(0.3f, 0.4f));
    EXPECT_EQ(f.x, c.x.val);
}

// Diffuse shading f = albedo(uv)/pi * Le * cos, hand-derived: df_c/dtexel = w * Le_c cos / pi,
// df_c/dLe_c = albedo_c cos / pi; the cosine depends on the normal n = (0,0,1) and light dir.
TEST(AdComposite, DiffuseShadingWithBilinearTexture) {
    const int W = 4, H = 4;
    std::vector<float> tex = make_texels(W, H);
    const float Le[3] = {5.f, 2.f, 1.f};
    begin_path<Real>();
    const Vec3<Real> n(0.f, 0.f, 1.f), l = normalize(Vec3<Real>(0.3f, 0.4f, 1.2f));
    const Real cos_t = max(dot(n, l), Real(0.f));
    const Vec3<Real> albedo = bilinear(TextureRef{tex.data(), W, H, 0}, Vec2<Real>(1.75f / 4, 3.25f / 4));
    const Vec3<Real> L(param(Le[0], 48), param(Le[1], 49), param(Le[2], 50));
    const Vec3<Real> f = albedo * L * (cos_t * float(1 / std::numbers::pi));
    const Real out = f.x + f.y + f.z;  // channel-weighted sum, as the estimators do for RGB
    GradientBuffer g(51);
    backward(out, 1.f, g);
    const double cosv = 1.2 / 1.3, inv_pi = 1 / std::numbers::pi;
    const int xs[4] = {1, 2, 1, 2}, ys[4] = {2, 2, 3, 3};
    const double w[4] = {0.1875, 0.0625, 0.5625, 0.1875};
    for (int c = 0; c < 3; ++c) {
        double a = 0;
        for (int k = 0; k < 4; ++k) {
            const ParamIndex p = ParamIndex(3 * (ys[k] * W + xs[k]) + c);
            EXPECT_NEAR(g[p], w[k] * Le[c] * cosv * inv_pi, 1e-6) << c << "," << k;
            a += w[k] * tex[p];
        }
        EXPECT_NEAR(g[ParamIndex(48 + c)], a * cosv * inv_pi, 1e-6);
    }
    EXPECT_EQ(g.count_nonzero(), 15u);
}

struct D3 {
    double x, y, z;
};
D3 sub(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 crs(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dt(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// inputs: o(3) d(3) v0(3) v1(3) v2(3) -> t, b1, b2, hit point (o + t d)
std::vector<double> intersect_d(const std::vector<double>& in) {
    auto V = [&](int k) { return D3{in[k], in[k + 1], in[k + 2]}; };
    const D3 o = V(0), d = V(3), v0 = V(6), e1 = sub(V(9), v0), e2 = sub(V(12), v0);
    const D3 p = crs(d, e2), s = sub(o, v0), q = crs(s, e1);
    const double inv = 1 / dt(e1, p), t = dt(e2, q) * inv;
    return {t, dt(s, p) * inv, dt(d, q) * inv, o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
}
std::vector<Real> intersect_ad(const std::vector<Real>& in) {
    auto V = [&](int k) { return Vec3<Real>(in[k], in[k + 1], in[k + 2]); };
    const Vec3<Real> o = V(0), d = V(3);
    const TriangleHit<Real> h = intersect_triangle(o, d, V(6), V(9), V(12));
    const Vec3<Real> p = o + d * h.t;
    return {h.t, h.b1, h.b2, p.x, p.y, p.z};
}

const std::vector<float> kRay = {0.2f,  0.3f,  2.f,  0.05f, -0.1f, -1.f,  // origin, direction
                                 -0.5f, -0.4f, 0.1f, 1.f,   -0.2f, -0.2f, 0.1f, 1.1f, 0.3f};

TEST(AdIntersect, CentralDifferences) {
    std::vector<float> vals;
    auto J = test::ad_jacobian(intersect_ad, kRay, &vals);
    auto F = test::fd_jacobian(intersect_d, kRay, kH);
    EXPECT_LE(test::max_rel_error(J, F), kTol);
    std::vector<double> ref = intersect_d(std::vector<double>(kRay.begin(), kRay.end()));
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(vals[k], ref[k], 1e-5);
}

// Hand-derived: with plane normal n, dt/do = -n/(n.d), dt/dd = -t n/(n.d), the hit point
// p = o + t d has dp/do = I - d n^T/(n.d), and translating all three vertices by delta moves
// t by n.delta/(n.d) (so sum_k dt/dv_k = -dt/do).
TEST(AdIntersect, HandDerivedGradients) {
    std::vector<float> vals;
    auto J = test::ad_jacobian(intersect_ad, kRay, &vals);
    const std::vector<double> in(kRay.begin(), kRay.end());
    const D3 d{in[3], in[4], in[5]}, v0{in[6], in[7], in[8]};
    const D3 n = crs(sub(D3{in[9], in[10], in[11]}, v0), sub(D3{in[12], in[13], in[14]}, v0));
    const double nd = dt(n, d), t = vals[0];
    const double nn[3] = {n.x, n.y, n.z}, dd[3] = {d.x, d.y, d.z};
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(J[0][i], -nn[i] / nd, 1e-5) << i;
        EXPECT_NEAR(J[0][3 + i], -t * nn[i] / nd, 1e-5) << i;
        EXPECT_NEAR(J[0][6 + i] + J[0][9 + i] + J[0][12 + i], nn[i] / nd, 1e-5) << i;
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(J[3 + j][i], (i == j) - dd[j] * nn[i] / nd, 1e-5);
        // barycentrics are invariant under moving the ray and the triangle together
        EXPECT_NEAR(J[1][i] + J[1][6 + i] + J[1][9 + i] + J[1][12 + i], 0.0, 1e-5);
        EXPECT_NEAR(J[2][i] + J[2][6 + i] + J[2][9 + i] + J[2][12 + i], 0.0, 1e-5);
    }
}

// Material form: the hit point re-evaluated from (b1, b2) as v0 + b1 e1 + b2 e2 has the same
// gradient in the vertices as o + t d when (b1, b2) are the AD barycentrics.
TEST(AdIntersect, BarycentricHitPointAgrees) {
    auto J1 = test::ad_jacobian(intersect_ad, kRay);
    auto J2 = test::ad_jacobian(
        [](const std::vector<Real>& in) {
            auto V = [&](int k) { return Vec3<Real>(in[k], in[k + 1], in[k + 2]); };
            const TriangleHit<Real> h = intersect_triangle(V(0), V(3), V(6), V(9), V(12));
            const Vec3<Real> p = V(6) + (V(9) - V(6)) * h.b1 + (V(12) - V(6)) * h.b2;
            return std::vector{h.t, h.b1, h.b2, p.x, p.y, p.z};
        },
        kRay);
    EXPECT_LE(test::max_rel_error(J1, J2), 1e-5);
}

TEST(AdIntersect, HitMaskAndParallelRay) {
    using V3 = Vec3<float>;
    const V3 v0(0.f, 0.f, 0.f), v1(1.f, 0.f, 0.f), v2(0.f, 1.f, 0.f);
    auto h = intersect_triangle(V3(0.25f, 0.25f, 1.f), V3(0.f, 0.f, -1.f), v0, v1, v2);
    EXPECT_TRUE(h.hit);
    EXPECT_FLOAT_EQ(h.t, 1.f);
    EXPECT_FLOAT_EQ(h.b1, 0.25f);
    EXPECT_FALSE(intersect_triangle(V3(0.8f, 0.8f, 1.f), V3(0.f, 0.f, -1.f), v0, v1, v2).hit);
    EXPECT_FALSE(intersect_triangle(V3(0.25f, 0.25f, 1.f), V3(0.f, 0.f, 1.f), v0, v1, v2).hit);
    auto p = intersect_triangle(V3(0.25f, 0.25f, 1.f), V3(1.f, 0.f, 0.f), v0, v1, v2);
    EXPECT_FALSE(p.hit);
    EXPECT_TRUE(std::isfinite(p.t) && std::isfinite(p.b1) && std::isfinite(p.b2));
}

// G = |nx.d| |ny.d| / |d|^4, d = y - x.
std::vector<double> gterm_d(const std::vector<double>& in) {
    const D3 x{in[0], in[1], in[2]}, nx{in[3], in[4], in[5]}, y{in[6], in[7], in[8]}, ny{in[9], in[10], in[11]};
    const D3 d = sub(y, x);
    const double r2 = dt(d, d);
    return {std::abs(dt(nx, d)) * std::abs(dt(ny, d)) / (r2 * r2)};
}

TEST(AdGeometryTerm, CentralDifferences) {
    const std::vector<float> x = {0.1f, -0.2f, 0.f, 0.f, 0.28f, 0.96f, 0.5f, 0.3f, 1.7f, 0.6f, 0.f, -0.8f};
    auto J = test::ad_jacobian(
        [](const std::vector<Real>& in) {
            auto V = [&](int k) { return Vec3<Real>(in[k], in[k + 1], in[k + 2]); };
            return std::vector{geometry_term(V(0), V(3), V(6), V(9))};
        },
        x);
    EXPECT_LE(test::max_rel_error(J, test::fd_jacobian(gterm_d, x, kH)), kTol);
}

// Facing parallel patches at distance h: G = 1/h^2, dG/dh = -2/h^3, no lateral derivative.
TEST(AdGeometryTerm, HandDerivedFacingPatches) {
    const float h = 1.5f;
    begin_path<Real>();
    const Vec3<Real> y(param(0.f, 0), param(0.f, 1), param(h, 2));
    const Real G = geometry_term(Vec3<Real>(0.f, 0.f, 0.f), Vec3<Real>(0.f, 0.f, 1.f), y, Vec3<Real>(0.f, 0.f, -1.f));
    backward(G, 1.f);
    EXPECT_FLOAT_EQ(G.val, 1.f / (h * h));
    EXPECT_FLOAT_EQ(derivative<float>(2), -2.f / (h * h * h));
    EXPECT_EQ(derivative<float>(0), 0.f);
    EXPECT_EQ(derivative<float>(1), 0.f);
    // Coincident points: G = 0, derivative 0, not NaN.
    begin_path<Real>();
    const Vec3<Real> z(param(0.f, 0), param(0.f, 1), param(0.f, 2));
    const Real G0 = geometry_term(Vec3<Real>(0.f, 0.f, 0.f), Vec3<Real>(0.f, 0.f, 1.f), z, Vec3<Real>(0.f, 0.f, -1.f));
    backward(G0, 1.f);
    EXPECT_EQ(G0.val, 0.f);
    EXPECT_EQ(derivative<float>(2), 0.f);
}

}  // namespace
}  // namespace psdr::ad
