// The one driver of the tape-differentiated estimators (interior, reparam, primary, pixel and
// secondary boundary). An estimator only records its per-sample contribution f(θ) on the tape,
// `estimator.record(sample) -> ad::Vec3<ad::Real>`, and says which pixels it lands in with what
// weight (SampleFootprint). A sink then runs begin → record → sweep → adjoints_finite → scatter:
// GradientSink scatters dL/dθ (GradientRenderer::backward), DerivativeSink dI/dθ_k
// (GradientRenderer::derivativeImage). Both passes run the same sampling loop with a different
// sink, as Mitsuba 3's render_forward and render_backward share one sample().
#pragma once
#include <tbb/task_arena.h>

#include <atomic>
#include <concepts>
#include <optional>
#include <span>
#include <vector>
#include <psdr/ad/ad.h>
#include <psdr/core/image.h>
#include <psdr/integrators/pipeline/ordered_gradients.h>

namespace psdr {

// The pixels a sample's contribution f lands in, with its detached per-channel weight in each
// (pixel q_j gains w_j ⊙ f): a camera sample adds f/spp to its own pixel; a boundary sample's f is
// its motion, and its weights are ±Δf/pdf on either side of its discontinuity.
struct SampleFootprint {
    int pixels[2] = {-1, -1};  // y·W + x, −1 when absent
    Color weights[2] = {Color(0.0f), Color(0.0f)};
};

template <class E, class S>
concept TapedEstimator = requires(const E& estimator, const S& sample) {
    { estimator.record(sample) } -> std::same_as<ad::Vec3<ad::Real>>;
};

// Records f(θ) on a fresh tape, sweeps dot(seed, f) and visits (i, seed·∂f/∂θ_i) for every
// parameter read. Returns false and visits nothing when some adjoint is not finite (1/r³
// overflowing as r → 0), so that one sample cannot poison dL/dθ.
template <class E, class S, class Visit>
requires TapedEstimator<E, S>
bool sweepGradient(const E& estimator, const S& sample, const Color& seed, Visit&& visit) {
    ad::begin_path<ad::Real>();
    const ad::Vec3<ad::Real> f = estimator.record(sample);
    ad::backward(ad::dot(f, ad::Vec3<ad::Real>(seed)), ad::Real(1.0f));  // one fused node, edges to f only
    const ad::Tape<float>& tape = ad::Tape<float>::local();
    if (!tape.adjoints_finite()) return false;
    tape.for_each_adjoint(visit);
    return true;
}

// ∂f/∂θ_k of the recorded contribution, per colour channel: one sweep each, or one for all when
// the channels are one node (a boundary sample's motion).
template <class E, class S>
requires TapedEstimator<E, S> Color sweepDerivative(const E& estimator, const S& sample, ad::ParamIndex k) {
    ad::begin_path<ad::Real>();
    const ad::Vec3<ad::Real> f = estimator.record(sample);
    const auto derivative = [k](const ad::Real& channel) {
        ad::backward(channel, ad::Real(1.0f));
        return ad::derivative<float>(k);
    };
    if (f.x.node == f.y.node && f.x.node == f.z.node) return Color(derivative(f.x));
    return Color(derivative(f.x), derivative(f.y), derivative(f.z));
}

// A sink's samples come in buckets (a camera pass's tiles, a boundary pass's chunks), each drawn
// by one thread in a fixed order; sums are kept per bucket and added in bucket order, so results
// do not depend on the thread count. A pass opens its buckets with beginPass and ends with endPass;
// `ownPixels` says that each bucket's samples land only in pixels of its own (a camera tile's).
class OrderedPass {
protected:
    static size_t thread() { return size_t(tbb::this_task_arena::current_thread_index()); }
    static size_t threads() { return size_t(tbb::this_task_arena::max_concurrency()); }
    std::atomic<uint64_t> nonFinite_{0};

public:
    uint64_t nonFinite() const { return nonFinite_.load(); }  // samples dropped as not finite
};

// dL/dθ for ∂L/∂I = adjoint (Eq. 16): each sample is seeded with detach(Σ_j w_j ∂L/∂I[q_j]).
class GradientSink : public OrderedPass {
public:
    GradientSink(const Image& adjoint, size_t parameters) : adjoint_(adjoint), gradient_(parameters, 0.0) {}
    const Image* adjoint() const { return &adjoint_; }

    void beginPass(size_t buckets, bool /*ownPixels*/ = false) { pass_.emplace(gradient_.size(), buckets, threads()); }

    template <class E, class S>
    void operator()(size_t bucket, const SampleFootprint& at, const E& estimator, const S& sample) {
        Color seed(0.0f);
        for (int j = 0; j < 2; ++j)
            if (at.pixels[j] >= 0) seed += adjoint_[size_t(at.pixels[j])] * at.weights[j];
        if (seed == Color(0.0f)) return;
        const size_t t = thread();
        if (!sweepGradient(estimator, sample, seed, [&](ad::ParamIndex i, float g) { pass_->add(t, bucket, i, g); }))
            nonFinite_.fetch_add(1, std::memory_order_relaxed);
    }

    // Adds the pass's sums to dL/dθ: each pass is summed on its own, then added.
    void endPass() {
        std::vector<double> sums(gradient_.size(), 0.0);
        pass_->reduce(sums);
        for (size_t i = 0; i < sums.size(); ++i) gradient_[i] += sums[i];
        pass_.reset();
    }

    std::vector<double>& gradient() { return gradient_; }

private:
    const Image& adjoint_;
    std::vector<double> gradient_;
    std::optional<TileOrderedGradients> pass_;
};

// dI/dθ_k per pixel: each sample adds w_j ∂f/∂θ_k to its pixels. A pass whose buckets own their
// pixels adds into the image directly (one thread per pixel, in a fixed order); otherwise the
// per-pixel channel sums are ordered like gradient entries (entry 3·pixel + channel).
class DerivativeSink : public OrderedPass {
public:
    DerivativeSink(ad::ParamIndex k, int width, int height)
        : k_(k), width_(width), height_(height), sums_(size_t(width) * size_t(height) * 3, 0.0) {}
    static const Image* adjoint() { return nullptr; }

    void beginPass(size_t buckets, bool ownPixels = false) {
        if (!ownPixels) pass_.emplace(sums_.size(), buckets, threads());
    }

    template <class E, class S>
    void operator()(size_t bucket, const SampleFootprint& at, const E& estimator, const S& sample) {
        const Color d = sweepDerivative(estimator, sample, k_);
        if (!isFinite(d)) {
            nonFinite_.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        if (d == Color(0.0f)) return;
        const size_t t = thread();
        for (int j = 0; j < 2; ++j)
            if (at.pixels[j] >= 0)
                for (int c = 0; c < 3; ++c) {
                    const size_t i = 3 * size_t(at.pixels[j]) + size_t(c);
                    const double value = double(d[c]) * double(at.weights[j][c]);
                    if (pass_) pass_->add(t, bucket, ad::ParamIndex(i), value);
                    else
                        sums_[i] += value;
                }
    }

    void endPass() {
        if (pass_) pass_->reduce(sums_);
        pass_.reset();
    }

    Image image() const {
        Image image(width_, height_);
        for (size_t i = 0; i < image.pixelCount(); ++i)
            image[i] = Color(sums_[3 * i], sums_[3 * i + 1], sums_[3 * i + 2]);
        return image;
    }

private:
    ad::ParamIndex k_;
    int width_, height_;
    std::vector<double> sums_;
    std::optional<TileOrderedGradients> pass_;
};

}  // namespace psdr
