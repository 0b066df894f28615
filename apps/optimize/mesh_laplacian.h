// The Laplacian smoothing penalty of a vertex parameter (a shape optimisation aid):
//   R(x) = (w / N) Σ_i ‖δ_i‖²,   δ_i = x_i − Σ_j ŵ_ij x_j,   ŵ_ij = w_ij / Σ_k w_ik,
// over the one-rings of the start mesh's OpenMesh halfedge adjacency, with uniform (w_ij = 1) or
// cotangent (w_ij = ½(cot α_ij + cot β_ij), clamped at 0) weights. The weights are those of the
// start mesh and stay fixed, like the material-form reference configuration, so R is a quadratic
// form with the exact gradient ∇R = (2w / N) Lᵀδ.
#pragma once
#include <span>
#include <vector>
#include <psdr/core/math.h>

namespace psdr {

enum class LaplacianWeights { Uniform, Cotangent };

class MeshLaplacian {
public:
    MeshLaplacian(std::span<const Vec3> positions, std::span<const glm::uvec3> triangles, LaplacianWeights weights);

    size_t vertexCount() const { return rowStart_.size() - 1; }
    // Faces OpenMesh's halfedge structure refuses (non-manifold edges, repeated corners): their
    // edges take no part in the one-rings.
    size_t skippedFaces() const { return skippedFaces_; }
    // The one-ring of a vertex (the adjacency the large-steps preconditioner also uses).
    std::span<const uint32_t> neighbours(size_t vertex) const {
        return std::span(neighbour_).subspan(rowStart_[vertex], rowStart_[vertex + 1] - rowStart_[vertex]);
    }

    // R(x) for x = 3 floats per vertex.
    double penalty(std::span<const float> xyz, double weight) const;
    // Adds ∇R to gradient (3 per vertex) and returns R.
    double addGradient(std::span<const float> xyz, double weight, std::span<double> gradient) const;

private:
    // δ = Lx, 3 per vertex.
    std::vector<double> apply(std::span<const float> xyz) const;

    // Row i of L is x_i − Σ ŵ x_j over neighbour_[rowStart_[i] .. rowStart_[i + 1]).
    std::vector<uint32_t> rowStart_, neighbour_;
    std::vector<double> weight_;  // ŵ_ij, row-normalised
    size_t skippedFaces_ = 0;
};

}  // namespace psdr
