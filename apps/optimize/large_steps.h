// The "large steps" preconditioner of Nicolet et al. 2021 for a vertex parameter: the vertex
// gradient g (3 per vertex) is replaced by (I + λL)⁻¹ g, with L = D − A the combinatorial
// Laplacian of the start mesh's one-rings. A sparse Cholesky factorisation (Eigen) is computed once;
// each application is two triangular solves. The smoothed gradient moves whole regions together,
// so large learning rates do not tear the mesh.
#pragma once
#include <memory>
#include <span>
#include <psdr/apps/optimize/mesh_laplacian.h>

namespace psdr {

class LargeStepsPreconditioner {
public:
    LargeStepsPreconditioner(const MeshLaplacian& adjacency, double lambda);
    LargeStepsPreconditioner(LargeStepsPreconditioner&&) noexcept;
    ~LargeStepsPreconditioner();

    // gradient ← (I + λL)⁻¹ gradient, in place. A gradient with a non-finite entry is left as it
    // is, so that the optimiser skips (and counts) exactly those entries instead of a smeared mesh.
    void apply(std::span<double> gradient) const;

private:
    struct Factorization;
    std::unique_ptr<Factorization> factorization_;
};

}  // namespace psdr
