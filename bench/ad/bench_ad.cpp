// psdr-bench-ad: cost of one representative path contribution (textured diffuse receiver, area
// emitter, geometry term, vertex/radiance/texel parameters) as float primal, taped scalar with
// backward and scatter, and taped packet. BM_Ratios reports grad_over_primal and packet_speedup
// measured side by side in one run, on thread CPU time, for paths in pixel order and in random
// order.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include <psdr/ad/ad.h>
#include <psdr/core/resources.h>

namespace psdr::ad {
namespace {

// Parameters: receiver vertices, emitter vertices, emitter radiance, albedo texels.
struct Scene {
    static constexpr int kGrid = 16, kTex = 256;
    std::vector<float> params;
    std::vector<std::int32_t> recv_tris, emit_tris;  // 3 vertex ids per triangle
    std::vector<float> recv_uv;                      // 2 per receiver vertex (constant)
    ParamIndex recv_base = 0, emit_base = 0, radiance = 0, texels = 0;

    Scene() {
        const int nv = (kGrid + 1) * (kGrid + 1);
        for (int j = 0; j <= kGrid; ++j)
            for (int i = 0; i <= kGrid; ++i) {
                const float u = float(i) / kGrid, v = float(j) / kGrid;
                params.insert(params.end(), {2.f * u - 1.f, 1.f - 2.f * v, 0.05f * std::sin(7.f * u * v)});
                recv_uv.insert(recv_uv.end(), {u, v});
            }
        for (int j = 0; j < kGrid; ++j)
            for (int i = 0; i < kGrid; ++i) {
                const int a = j * (kGrid + 1) + i, b = a + 1, c = a + kGrid + 1, d = c + 1;
                recv_tris.insert(recv_tris.end(), {a, c, b, b, c, d});
            }
        emit_base = ParamIndex(params.size());
        params.insert(params.end(), {-0.25f, -0.25f, 2.f, -0.25f, 0.25f, 2.f, 0.25f, -0.25f, 2.f, 0.25f, 0.25f, 2.f});
        emit_tris = {0, 1, 2, 1, 3, 2};  // area normals (0, 0, -0.25): towards the receiver
        radiance = ParamIndex(params.size());
        params.insert(params.end(), {10.f, 9.f, 8.f});
        texels = ParamIndex(params.size());
        for (int k = 0; k < 3 * kTex * kTex; ++k) params.push_back(0.2f + 0.6f * float((k * 7919) % 1000) / 1000.f);
        (void)nv;
    }
    TextureRef texture() const { return {params.data() + texels, kTex, kTex, texels}; }
};

// Sampled path inputs (non-differentiable), SoA so that a packet loads consecutive paths. Two
// orders: uniformly random receiver points (consecutive paths share no texels or vertices: the
// worst case for caches) and pixel order, as the renderer traces them: one path per pixel of a
// 64 x 64 image of the receiver seen from above, in scanlines, each with a random point in its
// pixel (neighbouring paths read neighbouring texels and the same vertices).
enum class Order { Random, Pixels };
struct Samples {
    std::vector<std::int32_t> recv_tri, emit_tri;
    std::vector<float> b1, b2, c1, c2, seed;
    Samples(const Scene& s, int n, Order order) {
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> U(0.f, 1.f);
        const int side = int(std::lround(std::sqrt(double(n))));
        for (int i = 0; i < n; ++i) {
            if (order == Order::Random) {
                recv_tri.push_back(std::int32_t(U(rng) * float(s.recv_tris.size() / 3 - 1)));
                emit_tri.push_back(std::int32_t(U(rng) * 1.99f));
                float a = U(rng), b = U(rng);
                if (a + b > 1) a = 1 - a, b = 1 - b;
                b1.push_back(a);
                b2.push_back(b);
            } else {
                // The grid cell and its triangle (a, c, b) or (b, c, d) under the pixel's point.
                const float u = (float(i % side) + U(rng)) / float(side), v = (float(i / side) + U(rng)) / float(side);
                const float gu = u * Scene::kGrid, gv = v * Scene::kGrid;
                const int ci = std::min(int(gu), Scene::kGrid - 1), cj = std::min(int(gv), Scene::kGrid - 1);
                const float fu = gu - float(ci), fv = gv - float(cj);
                const bool lower = fu + fv <= 1.f;
                recv_tri.push_back(std::int32_t(2 * (cj * Scene::kGrid + ci) + (lower ? 0 : 1)));
                b1.push_back(lower ? fv : 1.f - fu);
                b2.push_back(lower ? fu : fu + fv - 1.f);
                emit_tri.push_back(std::int32_t(U(rng) * 1.99f));
            }
            float a = U(rng), b = U(rng);
            if (a + b > 1) a = 1 - a, b = 1 - b;
            c1.push_back(a);
            c2.push_back(b);
            seed.push_back(0.5f + U(rng));  // detach(dL/dI * W / pdf)
        }
    }
};

template <class T>
T lanes(const float* a) {
    if constexpr (lanes_of<T> == 1) return T(a[0]);
    else {
        value_t<T> v;
        for (int l = 0; l < lanes_of<T>; ++l) v[l] = a[l];
        return T(v);
    }
}
template <class T>
index_t<T> index_lanes(const std::int32_t* a) {
    if constexpr (lanes_of<T> == 1) return a[0];
    else {
        index_t<T> v;
        for (int l = 0; l < lanes_of<T>; ++l) v[l] = a[l];
        return v;
    }
}
// The three vertex ids of triangle `tri`, read once per triangle (positions and uvs use them);
// packets load each lane's three index words at once (as floats, bit for bit).
template <class T>
PSDR_AD_INLINE std::array<index_t<T>, 3> triangle_vertices(const std::vector<std::int32_t>& tris, index_t<T> tri) {
    if constexpr (lanes_of<T> == 1) {
        return {tris[std::size_t(tri * 3)], tris[std::size_t(tri * 3 + 1)], tris[std::size_t(tri * 3 + 2)]};
    } else {
        using V = value_t<T>;
        V v[3];
        gather_n<3>(reinterpret_cast<const float*>(tris.data()), tri * 3, true_mask<mask_t<T>>(), v);
        return {std::bit_cast<index_t<T>>(v[0]), std::bit_cast<index_t<T>>(v[1]), std::bit_cast<index_t<T>>(v[2])};
    }
}
// The (constant) uv of receiver vertex v; packets load each lane's pair at once.
template <class T>
PSDR_AD_INLINE Vec2<T> vertex_uv(const Scene& s, index_t<T> v) {
    if constexpr (lanes_of<T> == 1) {
        return {T(s.recv_uv[std::size_t(v * 2)]), T(s.recv_uv[std::size_t(v * 2 + 1)])};
    } else {
        value_t<T> uv[2];
        gather_n<2>(s.recv_uv.data(), v * 2, true_mask<mask_t<T>>(), uv);
        return {T(uv[0]), T(uv[1])};
    }
}
// The position of vertex v (positions are parameters from `base`).
template <class T>
PSDR_AD_INLINE Vec3<T> vertex(const Scene& s, ParamIndex base, index_t<T> v) {
    return gather_param_vec3<T>(s.params.data() + base, v * 3, base);
}

// The path contribution, written once: L_e(y) * albedo(uv)/pi * G(x, y) * |J_y| per unit
// reference area of the emitter, projected on the channel weights of dL/dI.
template <class T>
T contribution(const Scene& s, const Samples& in, int i) {
    const index_t<T> rt = index_lanes<T>(&in.recv_tri[i]), et = index_lanes<T>(&in.emit_tri[i]);
    const T b1 = lanes<T>(&in.b1[i]), b2 = lanes<T>(&in.b2[i]);
    const T c1 = lanes<T>(&in.c1[i]), c2 = lanes<T>(&in.c2[i]);

    const auto rv = triangle_vertices<T>(s.recv_tris, rt), ev = triangle_vertices<T>(s.emit_tris, et);
    const Vec3<T> v0 = vertex<T>(s, s.recv_base, rv[0]), v1 = vertex<T>(s, s.recv_base, rv[1]),
                  v2 = vertex<T>(s, s.recv_base, rv[2]);
    const Vec3<T> x = barycentric(v0, v1, v2, value(b1), value(b2));
    const Vec3<T> nx = normalize(area_normal(v0, v1, v2));

    const Vec3<T> u0 = vertex<T>(s, s.emit_base, ev[0]), u1 = vertex<T>(s, s.emit_base, ev[1]),
                  u2 = vertex<T>(s, s.emit_base, ev[2]);

    // uv at the shading point from constant vertex uvs.
    Vec2<T> uv;
    for (int k = 0; k < 3; ++k) uv = uv + vertex_uv<T>(s, rv[k]) * (k == 0 ? 1.f - b1 - b2 : k == 1 ? b1 : b2);
    const Vec3<T> albedo = bilinear(s.texture(), uv);
    const Vec3<T> Le = param_vec3<T>(&s.params[s.radiance], s.radiance);

    // One-sided emitter: the test needs values only, so it records nothing. G(x, y) times the
    // material-form Jacobian |dA/d(c1,c2)| = |area normal| of the light point is one fused node.
    const auto front = dot(area_normal(value(u0), value(u1), value(u2)),
                           value(x) - barycentric(value(u0), value(u1), value(u2), value(c1), value(c2))) > 0.f;
    const T G = select(front, geometry_term(x, nx, u0, u1, u2, value(c1), value(c2)), T(0.f));
    const T rgb = dot(albedo * Le, Vec3<T>(0.3f / std::numbers::pi, 0.5f / std::numbers::pi, 0.2f / std::numbers::pi));
    return rgb * G;
}

// The same contribution's gradient written out by hand (reverse mode with every partial derived
// on paper, no tape): what an ideal source-transforming AD would run, the floor against which the
// tape's cost is read. Scatters exactly what backward(contribution<Real>) scatters.
void hand_gradient(const Scene& s, const Samples& in, int i, float seed, GradientBuffer& g) {
    const float b1 = in.b1[i], b2 = in.b2[i], c1 = in.c1[i], c2 = in.c2[i];
    const auto rv = triangle_vertices<float>(s.recv_tris, in.recv_tri[i]);
    const auto ev = triangle_vertices<float>(s.emit_tris, in.emit_tri[i]);
    const Vec3<float> v0 = vertex<float>(s, s.recv_base, rv[0]), v1 = vertex<float>(s, s.recv_base, rv[1]),
                      v2 = vertex<float>(s, s.recv_base, rv[2]);
    const Vec3<float> u0 = vertex<float>(s, s.emit_base, ev[0]), u1 = vertex<float>(s, s.emit_base, ev[1]),
                      u2 = vertex<float>(s, s.emit_base, ev[2]);
    const Vec3<float> x = barycentric(v0, v1, v2, b1, b2), n = area_normal(v0, v1, v2);
    const float l2 = dot(n, n), inv = l2 > FLT_MIN ? 1.f / std::sqrt(l2) : 0.f;
    const Vec3<float> nx = n * inv;
    if (!(dot(area_normal(u0, u1, u2), x - barycentric(u0, u1, u2, c1, c2)) > 0.f)) return;  // G = 0

    float u = 0.f, v = 0.f;
    const float w[3] = {1.f - b1 - b2, b1, b2};
    for (int k = 0; k < 3; ++k) {
        u = u + s.recv_uv[size_t(rv[k] * 2)] * w[k];
        v = v + s.recv_uv[size_t(rv[k] * 2 + 1)] * w[k];
    }
    const BilinearFootprint<float> f = bilinear_footprint(s.texture(), u, v);
    const std::int32_t corner[4] = {f.k00, f.k10, f.k01, f.k11};
    const float weight[4] = {f.w00, f.w10, f.w01, f.w11};
    const float* texel = s.params.data() + s.texels;
    const float* Le = s.params.data() + s.radiance;
    const float channel[3] = {0.3f / std::numbers::pi_v<float>, 0.5f / std::numbers::pi_v<float>,
                              0.2f / std::numbers::pi_v<float>};
    float albedo[3], rgb = 0.f;
    for (int c = 0; c < 3; ++c) {
        albedo[c] = 0.f;
        for (int k = 0; k < 4; ++k) albedo[c] += texel[corner[k] + c] * weight[k];
        rgb += albedo[c] * Le[c] * channel[c];
    }
    const TriangleGeometryTerm<float> G(x, nx, u0, u1, u2, c1, c2);

    // out = rgb · G
    const float dRgb = seed * G.G, dG = seed * rgb;
    for (int c = 0; c < 3; ++c) {
        const float dProduct = dRgb * channel[c];
        g.add(s.radiance + ParamIndex(c), double(dProduct * albedo[c]));
        for (int k = 0; k < 4; ++k) g.add(s.texels + ParamIndex(corner[k] + c), double(dProduct * Le[c] * weight[k]));
    }
    // The light triangle's vertices through G; the receiver's through x and nx = n/|n|, n = e1 × e2.
    const Vec3<float> dU[3] = {G.dv0 * dG, G.dv1 * dG, G.dv2 * dG};
    const Vec3<float> dx = G.dx * dG, dnx = G.dnx * dG;
    const Vec3<float> dn = (dnx - nx * dot(nx, dnx)) * inv;
    const Vec3<float> e1 = v1 - v0, e2 = v2 - v0;
    const Vec3<float> de1 = cross(e2, dn), de2 = cross(dn, e1);
    const Vec3<float> dV[3] = {dx * w[0] - de1 - de2, dx * b1 + de1, dx * b2 + de2};
    for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) {
            g.add(s.recv_base + ParamIndex(rv[k] * 3 + c), double(dV[k][c]));
            g.add(s.emit_base + ParamIndex(ev[k] * 3 + c), double(dU[k][c]));
        }
}

constexpr int kPaths = 4096;

struct Fixture;
void run_grad(Fixture& f, const Samples& in);
void run_hand(Fixture& f, const Samples& in);
void run_packet(Fixture& f, const Samples& in);

// The hand-written and the packet gradients must equal the scalar tape's, or their times mean
// nothing: each is summed over all paths of each order and compared with the tape's entry by
// entry (float partials in a different order and lane sums in double: 1e-5 of the largest entry
// covers their rounding, a wrong partial or a lost lane is off by far more).
struct Fixture {
    Scene scene;
    Samples random{scene, kPaths, Order::Random}, pixels{scene, kPaths, Order::Pixels};
    GradientBuffer grad{scene.params.size()};

    Fixture() {
        for (const Samples* in : {&random, &pixels}) {
            run_grad(*this, *in);
            const GradientBuffer tape = grad;
            using Run = void (*)(Fixture&, const Samples&);
            for (const auto& [run, name] :
                 {std::pair<Run, const char*>{run_hand, "hand-written"}, {run_packet, "packet"}}) {
                grad.clear();
                run(*this, *in);
                double largest = 0, worst = 0;
                for (std::size_t k = 0; k < grad.size(); ++k) {
                    largest = std::max(largest, std::abs(tape[ParamIndex(k)]));
                    worst = std::max(worst, std::abs(grad[ParamIndex(k)] - tape[ParamIndex(k)]));
                }
                if (!(worst <= 1e-5 * largest) || largest == 0) {
                    std::fprintf(
                        stderr,
                        "psdr-bench-ad: the %s gradient differs from the tape's by %g (largest entry %g, %s order)\n",
                        name, worst, largest, in == &random ? "random" : "pixel");
                    std::exit(1);
                }
            }
            grad.clear();
        }
    }
};
[[gnu::noinline]] Fixture& fixture() {
    static Fixture f;
    return f;
}

// Not inlined: callgrind_per_path.py reads their inclusive costs.
[[gnu::noinline]] float run_primal(Fixture& f, const Samples& in) {
    float sum = 0;
    for (int i = 0; i < kPaths; ++i) sum += contribution<float>(f.scene, in, i);
    return sum;
}
[[gnu::noinline]] void run_grad(Fixture& f, const Samples& in) {
    for (int i = 0; i < kPaths; ++i) {
        begin_path<Real>();
        const Real out = contribution<Real>(f.scene, in, i);
        backward(out, in.seed[i], f.grad);
    }
}
[[gnu::noinline]] void run_hand(Fixture& f, const Samples& in) {
    for (int i = 0; i < kPaths; ++i) hand_gradient(f.scene, in, i, in.seed[i], f.grad);
}
[[gnu::noinline]] void run_packet(Fixture& f, const Samples& in) {
    for (int i = 0; i < kPaths; i += kWidth) {
        begin_path<RealP>();
        const RealP out = contribution<RealP>(f.scene, in, i);
        backward(out, lanes<RealP>(&in.seed[i]), f.grad);
    }
}

// BM_Primal, BM_Gradient, BM_Packet, BM_Hand: one variant alone, on the pixel-ordered paths.
void BM_Primal(benchmark::State& st) {
    Fixture& f = fixture();
    for (auto _ : st) benchmark::DoNotOptimize(run_primal(f, f.pixels));
    st.SetItemsProcessed(st.iterations() * kPaths);
}
// One gradient pass over all paths per iteration, the buffer cleared in between.
void time_gradient(benchmark::State& st, void (*run)(Fixture&, const Samples&)) {
    Fixture& f = fixture();
    for (auto _ : st) {
        run(f, f.pixels);
        f.grad.clear();
    }
    st.SetItemsProcessed(st.iterations() * kPaths);
}
void BM_Gradient(benchmark::State& st) {
    time_gradient(st, run_grad);
    st.counters["tape_nodes"] = double(Tape<float>::local().size());
}
void BM_Packet(benchmark::State& st) {
    time_gradient(st, run_packet);
    st.counters["lanes"] = kWidth;
}
void BM_Hand(benchmark::State& st) { time_gradient(st, run_hand); }

// The four variants interleaved in one loop, so the ratios come from the same process state;
// BM_Ratios/pixel_order is the representative case, BM_Ratios/random_order the worst locality.
void BM_Ratios(benchmark::State& st, Order order) {
    Fixture& f = fixture();
    const Samples& in = order == Order::Pixels ? f.pixels : f.random;
    double t_primal = 0, t_grad = 0, t_packet = 0, t_hand = 0;
    for (auto _ : st) {
        const double t0 = threadCpuSeconds();
        benchmark::DoNotOptimize(run_primal(f, in));
        const double t1 = threadCpuSeconds();
        run_grad(f, in);
        const double t2 = threadCpuSeconds();
        run_packet(f, in);
        const double t3 = threadCpuSeconds();
        run_hand(f, in);
        const double t4 = threadCpuSeconds();
        f.grad.clear();
        t_primal += t1 - t0;
        t_grad += t2 - t1;
        t_packet += t3 - t2;
        t_hand += t4 - t3;
    }
    const double n = double(st.iterations()) * kPaths;
    st.counters["ns_primal_per_path"] = 1e9 * t_primal / n;
    st.counters["ns_grad_per_path"] = 1e9 * t_grad / n;
    st.counters["ns_packet_per_path"] = 1e9 * t_packet / n;
    st.counters["ns_hand_per_path"] = 1e9 * t_hand / n;
    st.counters["grad_over_primal"] = t_grad / t_primal;
    st.counters["packet_speedup"] = t_grad / t_packet;
    st.counters["hand_over_primal"] = t_hand / t_primal;  // the floor: no tape at all
    st.counters["lanes"] = kWidth;
    st.counters["tape_nodes"] = double(Tape<float>::local().size());  // nodes + leaves
    st.counters["tape_edges"] = double(Tape<float>::local().edge_count());
}

BENCHMARK(BM_Primal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Packet)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hand)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ratios, pixel_order, Order::Pixels)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_Ratios, random_order, Order::Random)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

}  // namespace
}  // namespace psdr::ad

BENCHMARK_MAIN();
