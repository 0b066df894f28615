// No heap allocation per path after warm-up: operator new is replaced by a counting version
// and a scalar and a packet path contribution (with gradient scatter) are run many times.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <psdr/ad/ad.h>

namespace {
std::atomic<long> g_news{0};
}

void* operator new(std::size_t n) {
    ++g_news;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
    ++g_news;
    const std::size_t al = std::size_t(a);
    if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace psdr::ad {
namespace {

template <class T>
T path(const std::vector<float>& tex, float u, float v, float k) {
    const Vec3<T> a(param<T>(1.f + k, 0), param<T>(0.5f, 1), param<T>(0.25f, 2));
    const Vec3<T> n = normalize(cross(a, Vec3<T>(0.f, 0.f, 1.f)) + Vec3<T>(0.f, 0.f, 0.1f));
    const Vec3<T> c = bilinear(TextureRef{tex.data(), 16, 16, 3}, Vec2<T>(T(u), T(v)));
    return dot(c, n) * geometry_term(a, n, Vec3<T>(0.f, 0.f, 2.f), Vec3<T>(0.f, 0.f, -1.f));
}

TEST(AdAlloc, CounterSeesAllocations) {
    const long before = g_news;
    std::vector<int>* v = new std::vector<int>(100);
    delete v;
    EXPECT_GE(g_news - before, 2);  // the counter works, so a zero below is meaningful
}

TEST(AdAlloc, NoAllocationPerPathAfterWarmUp) {
    std::vector<float> tex(3 * 16 * 16, 0.5f);
    GradientBuffer g(3 + tex.size());
    auto run = [&](int paths) {
        for (int i = 0; i < paths; ++i) {
            const float u = float(i % 97) / 97.f, v = float(i % 89) / 89.f;
            begin_path<Real>();
            backward(path<Real>(tex, u, v, float(i % 3)), 0.5f, g);
            begin_path<RealP>();
            backward(path<RealP>(tex, u, v, float(i % 3)), RealP(0.25f), g);
            if (i % 64 == 63) g.clear();
        }
    };
    run(200);  // warm-up: the tapes reach their working size
    const long before = g_news;
    run(10000);
    EXPECT_EQ(g_news - before, 0);
    EXPECT_GT(Tape<float>::local().size(), 25u);  // 30 ids: fused nodes and leaves
    EXPECT_GT(Tape<float>::local().edge_count(), 40u);
}

}  // namespace
}  // namespace psdr::ad
