#include <psdr/apps/optimize/mesh_laplacian.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>

namespace psdr {
namespace {

using HalfedgeMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// OpenMesh reports each face it refuses on omerr; we count them instead.
struct QuietOpenMesh {
    QuietOpenMesh() { omerr().disable(); }
    ~QuietOpenMesh() { omerr().enable(); }
};

glm::dvec3 position(std::span<const float> xyz, size_t vertex) {
    return {xyz[3 * vertex], xyz[3 * vertex + 1], xyz[3 * vertex + 2]};
}

// cot of the angle at `apex` of the triangle (apex, a, b); 0 for a degenerate triangle.
double cotangent(const glm::dvec3& apex, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 u = a - apex, v = b - apex;
    const double sine = glm::length(glm::cross(u, v));
    return sine > 0.0 ? glm::dot(u, v) / sine : 0.0;
}

// ½ cot of the angle opposite the halfedge's edge in the halfedge's face (0 on the boundary).
double halfCotangent(const HalfedgeMesh& mesh, std::span<const float> xyz, HalfedgeMesh::HalfedgeHandle h) {
    if (mesh.is_boundary(h)) return 0.0;
    const int from = mesh.from_vertex_handle(h).idx(), to = mesh.to_vertex_handle(h).idx();
    const int apex = mesh.to_vertex_handle(mesh.next_halfedge_handle(h)).idx();
    return 0.5 * cotangent(position(xyz, size_t(apex)), position(xyz, size_t(from)), position(xyz, size_t(to)));
}

}  // namespace

MeshLaplacian::MeshLaplacian(std::span<const Vec3> positions, std::span<const glm::uvec3> triangles,
                             LaplacianWeights weights) {
    const std::span<const float> xyz(reinterpret_cast<const float*>(positions.data()), 3 * positions.size());
    HalfedgeMesh mesh;
    for (const Vec3& p : positions) mesh.add_vertex(HalfedgeMesh::Point(p.x, p.y, p.z));
    {
        const QuietOpenMesh quiet;
        for (const glm::uvec3& t : triangles) {
            const bool added =
                mesh.add_face(mesh.vertex_handle(t[0]), mesh.vertex_handle(t[1]), mesh.vertex_handle(t[2])).is_valid();
            skippedFaces_ += added ? 0 : 1;
        }
    }
    rowStart_.push_back(0);
    for (const auto v : mesh.vertices()) {
        const size_t begin = neighbour_.size();
        double sum = 0.0;
        for (const auto h : mesh.voh_range(v)) {
            const double w = weights == LaplacianWeights::Uniform
                                 ? 1.0
                                 : std::max(0.0, halfCotangent(mesh, xyz, h) +
                                                     halfCotangent(mesh, xyz, mesh.opposite_halfedge_handle(h)));
            neighbour_.push_back(uint32_t(mesh.to_vertex_handle(h).idx()));
            weight_.push_back(w);
            sum += w;
        }
        // A one-ring without a positive cotangent weight (degenerate or all obtuse) falls back to uniform.
        const size_t count = neighbour_.size() - begin;
        for (size_t k = begin; k < neighbour_.size(); ++k)
            weight_[k] = sum > 0.0 ? weight_[k] / sum : 1.0 / double(count);
        rowStart_.push_back(uint32_t(neighbour_.size()));
    }
}

std::vector<double> MeshLaplacian::apply(std::span<const float> xyz) const {
    std::vector<double> delta(3 * vertexCount(), 0.0);
    for (size_t i = 0; i < vertexCount(); ++i) {
        if (rowStart_[i] == rowStart_[i + 1]) continue;  // an isolated vertex is not smoothed
        glm::dvec3 d = position(xyz, i);
        for (uint32_t k = rowStart_[i]; k < rowStart_[i + 1]; ++k) d -= weight_[k] * position(xyz, neighbour_[k]);
        for (int c = 0; c < 3; ++c) delta[3 * i + size_t(c)] = d[c];
    }
    return delta;
}

double MeshLaplacian::penalty(std::span<const float> xyz, double weight) const {
    double sum = 0.0;
    for (const double d : apply(xyz)) sum += d * d;
    return weight * sum / double(vertexCount());
}

double MeshLaplacian::addGradient(std::span<const float> xyz, double weight, std::span<double> gradient) const {
    const std::vector<double> delta = apply(xyz);
    const double scale = 2.0 * weight / double(vertexCount());
    double sum = 0.0;
    // ∇R = scale · Lᵀδ: row i scatters δ_i to x_i and −ŵ_ij δ_i to each neighbour j.
    for (size_t i = 0; i < vertexCount(); ++i) {
        if (rowStart_[i] == rowStart_[i + 1]) continue;
        for (size_t c = 0; c < 3; ++c) {
            const double d = delta[3 * i + c];
            sum += d * d;
            gradient[3 * i + c] += scale * d;
            for (uint32_t k = rowStart_[i]; k < rowStart_[i + 1]; ++k)
                gradient[3 * size_t(neighbour_[k]) + c] -= scale * weight_[k] * d;
        }
    }
    return weight * sum / double(vertexCount());
}

}  // namespace psdr
