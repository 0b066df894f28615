#include <psdr/apps/optimize/large_steps.h>

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <psdr/core/error.h>

namespace psdr {

struct LargeStepsPreconditioner::Factorization {
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt;
};

LargeStepsPreconditioner::LargeStepsPreconditioner(const MeshLaplacian& adjacency, double lambda)
    : factorization_(std::make_unique<Factorization>()) {
    // I + λ(D − A): symmetric positive definite for λ > 0 (a one-ring is symmetric by construction).
    const auto n = Eigen::Index(adjacency.vertexCount());
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index i = 0; i < n; ++i) {
        const std::span<const uint32_t> ring = adjacency.neighbours(size_t(i));
        entries.emplace_back(i, i, 1.0 + lambda * double(ring.size()));
        for (const uint32_t j : ring) entries.emplace_back(i, Eigen::Index(j), -lambda);
    }
    Eigen::SparseMatrix<double> system(n, n);
    system.setFromTriplets(entries.begin(), entries.end());
    factorization_->llt.compute(system);
    if (factorization_->llt.info() != Eigen::Success)
        fail("", "large_steps", "the system I + λL could not be factorised");
}

LargeStepsPreconditioner::LargeStepsPreconditioner(LargeStepsPreconditioner&&) noexcept = default;
LargeStepsPreconditioner::~LargeStepsPreconditioner() = default;

void LargeStepsPreconditioner::apply(std::span<double> gradient) const {
    if (!std::all_of(gradient.begin(), gradient.end(), [](double g) { return std::isfinite(g); })) return;
    // The gradient as an N × 3 row-major matrix: one solve for the x, y and z columns.
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    Eigen::Map<Rows> g(gradient.data(), Eigen::Index(gradient.size() / 3), 3);
    const Rows smoothed = factorization_->llt.solve(g);
    g = smoothed;
}

}  // namespace psdr
