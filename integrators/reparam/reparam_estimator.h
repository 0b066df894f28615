// The reparameterised estimator of visibility derivatives (Loubet et al. 2019) for direct
// illumination, `--boundary reparam`: per camera sample, the pixel integral and the emitter integral
// at the shading point are each re-parameterised by a rotation R(θ) (Eq. 19) that follows the
// occluder found by a few auxiliary rays (§4.3, Appendix C), so that their discontinuities do not
// move with θ (Eq. 14-15) and the tape derivative of the estimate already holds the visibility
// derivatives. The primary, pixel and secondary boundary terms are not sampled. An emitter
// integral of large support is first convolved with a vMF kernel (§4.2, Eq. 16-18), so that each
// light sample gets its own rotation, which follows the occluder inside the kernel's support;
// antithetic pairs of kernel means and of light directions (§5.4) lower its variance.
//
// Two discontinuities of our scenes are not silhouettes and do not move with R: the box filter's
// pixel border and the outline of a (sharp) area emitter. The reparameterised integral runs over
// the pre-image of the pixel (of the emitter) under R, whose border moves; its derivative is the
// flux −∮ f (v_R·n) dl through that fixed, known border, sampled with one point per integral
// (Reynolds transport; the paper avoids it with smooth filters and smooth emitters, §6).
#pragma once
#include <atomic>
#include <optional>
#include <span>
#include <vector>

#include <psdr/core/distribution.h>
#include <psdr/core/rng.h>
#include <psdr/geometry/differentiable_scene.h>
#include <psdr/integrators/forward/forward_renderer.h>
#include <psdr/integrators/interior/material_contribution.h>
#include <psdr/integrators/reparam/reparam_options.h>
#include <psdr/integrators/reparam/rotation.h>

namespace psdr {

class ReparamEstimator {
public:
    ReparamEstimator(const DifferentiableScene& scene, const RenderOptions& pass, const ReparamOptions& reparam);

    // Records on the current tape (the sink begins the path) the estimate of a camera sample, whose
    // θ-derivative is that sample's dI/dθ (RGB, before division by spp).
    ad::Vec3<ad::Real> record(const CameraSample& sample) const;

    // Rays traced by record() so far (auxiliary, border and outline rays).
    uint64_t rays() const { return rays_.load(std::memory_order_relaxed); }

private:
    // A boundary edge of an emitter's mesh with its outward normal in the emitter's plane.
    struct OutlineEdge {
        uint32_t shape, v0, v1, face;
        Vec3 outward;
    };
    // The reparameterisation of one emitter's integral at a shading point: its rotation, the
    // fraction of auxiliary rays that reached the emitter (the control variate's α, §5) and, when
    // the integral is convolved (§4.2), the kernel's mean ω, whose auxiliary rays lie around it.
    struct EmitterFrame {
        Rotation<ad::Real> rotation;
        float visible;
        std::optional<Vec3> kernel;
    };
    // The frames of one emitter integral: one rotation for the whole emitter or, convolved, one
    // kernel frame per mean (two with ReparamOptions::antitheticKernels), whose estimates are averaged.
    struct EmitterFrames {
        EmitterFrame frame[2];
        int count = 1;
        std::span<const EmitterFrame> all() const { return {frame, size_t(count)}; }
        bool convolved() const { return frame[0].kernel.has_value(); }
    };
    // What the emitter terms read of the shading point, on the tape.
    struct Shading {
        const SurfacePoint& point;
        Vec3 wo, origin;                              // towards the camera; the offset origin of rays leaving the point
        ad::Vec3<ad::Real> position, normal, albedo;  // x1(θ), n1, the albedo at x1(θ)
    };

    Rotation<ad::Real> pixelRotation(int x, int y, Rng& rng) const;
    ad::Vec3<ad::Real> pixelBorderFlux(int x, int y, const Rotation<ad::Real>& pixel, Rng& rng) const;
    bool convolved(const Shading& x1, uint32_t shape) const;
    EmitterFrame emitterFrame(const Shading& x1, uint32_t shape, Rng& rng) const;
    EmitterFrame kernelFrame(const Shading& x1, uint32_t shape, const Vec3& mean, Rng& rng) const;
    EmitterFrames kernelFrames(const Shading& x1, uint32_t shape, const Vec3& wi, Rng& rng) const;
    EmitterFrames framesFor(const Shading& x1, uint32_t shape, const Vec3& wi, Rng& rng) const;
    ad::Vec3<ad::Real> emitterIntegrand(const Shading& x1, const EmitterFrame& frame, const Vec3& wi, uint32_t triangle,
                                        float weight, bool fixedScene = false) const;
    // emitterIntegrand of the light sample and, convolved, of its mirrored partner (averaged).
    ad::Vec3<ad::Real> lightSampleIntegrand(const Shading& x1, const EmitterFrame& frame, const Vec3& wi,
                                            uint32_t triangle, float weight) const;
    ad::Vec3<ad::Real> outlineFlux(const Shading& x1, const std::optional<EmitterFrames>& light, uint32_t lightShape,
                                   Rng& rng) const;

    const DifferentiableScene& scene_;
    const Camera& camera_;
    ContributionContext ctx_;
    const RenderOptions& pass_;
    const ReparamOptions& reparam_;
    PathSampler borderPaths_;                     // the radiance at a pixel-border point (no reuse)
    std::vector<Distribution1D> emitterArea_;     // per shape: its triangles by area (emitters only)
    std::vector<double> outlineOfShape_;          // per shape: the length of its outline
    std::vector<std::pair<Vec3, float>> bounds_;  // per shape: bounding sphere (centre, radius), emitters only
    std::vector<OutlineEdge> outline_;
    Distribution1D outlineLength_;
    double outlineTotal_ = 0.0;
    mutable std::atomic<uint64_t> rays_{0};
};

}  // namespace psdr
