// The physics written once on the scalar type (docs/architecture.md, "Emitters and materials"):
// each function that the forward path runs on float and the taped contributions on ad::Real gives
// the same value bit for bit on both, and its taped derivative matches a central difference of the
// float version.
#include <gtest/gtest.h>

#include <psdr/integrators/forward/direct_lighting.h>
#include <psdr/integrators/interior/material_contribution.h>
#include "tests/ad/ad_test_util.h"
#include "tests/support/test_scene.h"

namespace psdr::test {
namespace {

using ad::Real;
using ad::test::Matrix;
using TapedFunction = std::function<std::vector<Real>(const std::vector<Real>&)>;
using FloatFunction = std::function<std::vector<float>(const std::vector<float>&)>;

// The taped function's values equal the float function's bit for bit at x, and its Jacobian
// matches central differences of the float function (step h, relative error below tolerance).
void expectSameOnFloatAndTape(const TapedFunction& taped, const FloatFunction& f, const std::vector<float>& x,
                              double h = 1e-3, double tolerance = 2e-3) {
    std::vector<float> values;
    const Matrix J = ad::test::ad_jacobian(taped, x, &values);
    const std::vector<float> expected = f(x);
    ASSERT_EQ(values.size(), expected.size());
    for (size_t j = 0; j < values.size(); ++j) EXPECT_EQ(values[j], expected[j]) << "output " << j;
    const auto reference = [&](const std::vector<double>& xd) {
        const std::vector<float> out = f(std::vector<float>(xd.begin(), xd.end()));
        return std::vector<double>(out.begin(), out.end());
    };
    EXPECT_LT(ad::test::max_rel_error(J, ad::test::fd_jacobian(reference, x, h)), tolerance);
}

std::vector<float> channels(const Color& c) { return {c.x, c.y, c.z}; }
std::vector<Real> channels(const ad::Vec3<Real>& c) { return {c.x, c.y, c.z}; }
Color color(const std::vector<float>& x, size_t i) { return Color(x[i], x[i + 1], x[i + 2]); }
ad::Vec3<Real> color(const std::vector<Real>& x, size_t i) { return ad::Vec3<Real>(x[i], x[i + 1], x[i + 2]); }

AreaEmitter spot(bool smooth) {
    AreaEmitter e;
    e.radiance = Color(2.0f, 3.0f, 4.0f);
    e.exponent = 3.0f;
    e.smoothWidth = smooth ? 0.25f : 0.0f;
    return e;
}

TEST(PhysicsOnT, EmitterEvalOfCosineAndUv) {
    for (bool smooth : {false, true}) {
        const AreaEmitter e = spot(smooth);
        for (const std::vector<float>& x :
             {std::vector<float>{0.7f, 0.1f, 0.6f}, {0.3f, 0.5f, 0.2f}, {0.9f, 0.92f, 0.15f}})
            expectSameOnFloatAndTape(
                [&](const std::vector<Real>& in) { return std::vector<Real>{e.eval(in[0], in[1], in[2])}; },
                [&](const std::vector<float>& in) { return std::vector<float>{e.eval(in[0], in[1], in[2])}; }, x);
    }
}

TEST(PhysicsOnT, EmitterEvalAtFixedUvAndBehind) {
    const AreaEmitter e = spot(true);
    // The material-form contribution's case: cos θ on the tape, uv fixed on a material point.
    expectSameOnFloatAndTape(
        [&](const std::vector<Real>& in) { return std::vector<Real>{e.eval(in[0], 0.1f, 0.6f)}; },
        [&](const std::vector<float>& in) { return std::vector<float>{e.eval(in[0], 0.1f, 0.6f)}; }, {0.6f});
    // Nothing behind the emitter, on either type, and no derivative there.
    std::vector<float> values;
    const Matrix J = ad::test::ad_jacobian(
        [&](const std::vector<Real>& in) { return std::vector<Real>{e.eval(in[0], 0.5f, 0.5f)}; }, {-0.2f}, &values);
    EXPECT_EQ(values[0], 0.0f);
    EXPECT_EQ(e.eval(-0.2f, 0.5f, 0.5f), 0.0f);
    EXPECT_EQ(J[0][0], 0.0);
}

TEST(PhysicsOnT, EmittedRadianceOfTapedRadiance) {
    const AreaEmitter e = spot(true);
    expectSameOnFloatAndTape(
        [&](const std::vector<Real>& in) { return channels(e.emitted(color(in, 0), in[3], in[4], in[5])); },
        [&](const std::vector<float>& in) { return channels(e.emitted(color(in, 0), in[3], in[4], in[5])); },
        {2.0f, 3.0f, 4.0f, 0.8f, 0.2f, 0.7f});
    // The forward convenience is the same formula with the emitter's own radiance.
    EXPECT_EQ(e.emitted(0.8f, Vec2(0.2f, 0.7f)), e.emitted(e.radiance, 0.8f, 0.2f, 0.7f));
}

TEST(PhysicsOnT, DiffuseEvalOfTapedAlbedo) {
    expectSameOnFloatAndTape([](const std::vector<Real>& in) { return channels(DiffuseMaterial::eval(color(in, 0))); },
                             [](const std::vector<float>& in) { return channels(DiffuseMaterial::eval(color(in, 0))); },
                             {0.2f, 0.5f, 0.9f});
    EXPECT_TRUE(DiffuseMaterial::reflects(-0.3f, -0.1f));
    EXPECT_FALSE(DiffuseMaterial::reflects(0.3f, -0.1f));
}

TEST(PhysicsOnT, UnshadowedContributionOfEmitterAlbedoAndGeometry) {
    // L_e·f_s·G with the radiance, cos θ0, the albedo and two factors of G as the inputs, for a
    // spot emitter: a contribution on float (ad::Vec3<float>) and on the tape are the same code.
    const AreaEmitter e = spot(false);
    const std::vector<float> x{5.0f, 4.0f, 3.0f, 0.75f, 0.3f, 0.6f, 0.8f, 0.35f, 1.7f};
    const auto contribution = [&](const auto& in) {
        using T = std::decay_t<decltype(in[0])>;
        const ad::Vec3<T> L(in[0], in[1], in[2]), albedo(in[4], in[5], in[6]);
        const ad::Vec3<T> c = unshadowedContribution(L, albedo, e.eval(in[3], 0.4f, 0.4f), in[7], in[8]);
        return std::vector<T>{c.x, c.y, c.z};
    };
    expectSameOnFloatAndTape(contribution, contribution, x);
    // The forward estimate (Color) multiplies the emitted radiance first: the same value up to rounding.
    const Color forward = unshadowedContribution(color(x, 0), color(x, 4), e.eval(x[3], 0.4f, 0.4f), x[7] * x[8]);
    const std::vector<float> onFloat = contribution(x);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(forward[c], onFloat[size_t(c)], 1e-6f * onFloat[size_t(c)]);
}

TEST(PhysicsOnT, MeshUvOfTapedBarycentrics) {
    TriangleMesh mesh;
    mesh.cornerUVs = {Vec2(0.1f, 0.2f), Vec2(0.9f, 0.3f), Vec2(0.4f, 0.95f)};
    expectSameOnFloatAndTape(
        [&](const std::vector<Real>& in) {
            const ad::Vec2<Real> uv = mesh.uv(0, ad::Vec2<Real>(in[0], in[1]));
            return std::vector<Real>{uv.x, uv.y};
        },
        [&](const std::vector<float>& in) {
            const Vec2 uv = mesh.uv(0, Vec2(in[0], in[1]));
            return std::vector<float>{uv.x, uv.y};
        },
        {0.3f, 0.45f});
}

// A textured (2×2 texels), translated quad under a light, with quad.translate and tex.albedo.
std::unique_ptr<DifferentiableScene> texturedQuad(const TempDir& dir) {
    Image texture(2, 2);
    texture(0, 0) = Color(0.1f, 0.2f, 0.3f), texture(1, 0) = Color(0.9f, 0.1f, 0.4f);
    texture(0, 1) = Color(0.5f, 0.6f, 0.2f), texture(1, 1) = Color(0.3f, 0.8f, 0.7f);
    writeImage(texture, dir.path() / "albedo.exr");
    const nlohmann::json scene = {
        {"camera",
         {{"eye", {0, 0, 3}},
          {"target", {0, 0, 0}},
          {"up", {0, 1, 0}},
          {"fov_y_deg", 40},
          {"width", 4},
          {"height", 4}}},
        {"materials", {{"tex", {{"type", "diffuse"}, {"albedo", {{"texture", "albedo.exr"}}}}}}},
        {"shapes",
         {{{"name", "quad"},
           {"type", "rectangle"},
           {"size", {1, 1}},
           {"material", "tex"},
           {"transform", {{"translate", {0.2, -0.1, 0.3}}}}},
          {{"name", "light"},
           {"type", "rectangle"},
           {"size", {1, 1}},
           {"emitter", {{"radiance", {1, 1, 1}}}},
           {"transform", {{"translate", {0, 0, 2}}, {"rotate", {{"axis", {1, 0, 0}}, {"angle_deg", 180}}}}}}}}};
    return differentiableScene(dir, scene, {"quad.translate", "tex.albedo"});
}

TEST(PhysicsOnT, MaterialPointPositionAndAlbedo) {
    // A textured, translated quad: the material point's position follows the translation, and the
    // albedo read through its parameter at a uv on the tape equals the texture's lookup.
    TempDir dir;
    const auto s = texturedQuad(dir);
    const Camera& camera = s->scene().cameras[0];
    const ContributionContext ctx{s->scene(), s->geometry(), s->parameters(), camera};
    const Vec2 bary(0.25f, 0.5f);
    ad::Tape<float>::local().clear();
    const ad::Vec3<Real> x = s->geometry().position<Real>(0, bary);
    const ad::Vec3<float> xf = s->geometry().position<float>(0, bary);
    const Vec3 expected = s->scene().shapes[0].mesh.point(0, bary);
    EXPECT_EQ(Vec3(x.x.val, x.y.val, x.z.val), Vec3(xf.x, xf.y, xf.z));
    EXPECT_NEAR(xf.x, expected.x, 1e-6f);
    EXPECT_NEAR(xf.y, expected.y, 1e-6f);
    EXPECT_NEAR(xf.z, expected.z, 1e-6f);
    ad::backward(x.x, 1.0f);
    const ad::ParamIndex translate = s->parameters().base(ParameterKind::Translate, 0);
    EXPECT_EQ(ad::derivative<float>(translate), 1.0f);  // ∂x/∂t_x
    EXPECT_EQ(ad::derivative<float>(translate + 1), 0.0f);

    const DiffuseMaterial& material = s->scene().materials[0];
    const Vec2 uv(0.3f, 0.6f);
    ad::Tape<float>::local().clear();
    const ad::Vec3<Real> a = ctx.albedo<Real>(material, 0, ad::Vec2<Real>(Real(uv.x), Real(uv.y)));
    const Color af = material.albedo.eval(uv);
    EXPECT_EQ(Color(a.x.val, a.y.val, a.z.val), af);
}

// The albedo at a moving uv (the reparameterised estimator's x1(θ)): read through its parameter
// at a uv on the tape, its derivative with respect to the uv is the texture's bilinear slope. The
// taped lookup interpolates in its own order, so its values agree with Texture::eval to rounding
// (a few ulp), not bit for bit.
TEST(PhysicsOnT, AlbedoThroughAMovingUv) {
    TempDir dir;
    const auto s = texturedQuad(dir);
    const ContributionContext ctx{s->scene(), s->geometry(), s->parameters(), s->scene().cameras[0]};
    const DiffuseMaterial& material = s->scene().materials[0];
    // Between texel centres (0.25 and 0.75 in each axis) the bilinear lookup is smooth.
    const TapedFunction taped = [&](const std::vector<Real>& in) {
        return channels(ctx.albedo<Real>(material, 0, ad::Vec2<Real>(in[0], in[1])));
    };
    const auto lookup = [&](const std::vector<double>& in) {
        const Color c = material.albedo.eval(Vec2(float(in[0]), float(in[1])));
        return std::vector<double>{c.x, c.y, c.z};
    };
    for (const Vec2 uv : {Vec2(0.3f, 0.6f), Vec2(0.6f, 0.35f)}) {
        std::vector<float> values;
        const Matrix J = ad::test::ad_jacobian(taped, {uv.x, uv.y}, &values);
        const std::vector<double> expected = lookup({uv.x, uv.y});
        for (size_t c = 0; c < 3; ++c) EXPECT_NEAR(values[c], expected[c], 1e-6) << "channel " << c;
        // The slopes are of order 1 (texels differ by up to 0.8 over half a texture).
        EXPECT_LT(ad::test::max_rel_error(J, ad::test::fd_jacobian(lookup, {uv.x, uv.y}, 1e-3)), 2e-3);
    }
}

}  // namespace
}  // namespace psdr::test
