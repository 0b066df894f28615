// J^B of multi-directional sampling (Eq. 23, docs/derivations.md §3.3) against a finite-difference
// Jacobian of the sampling map itself, in random configurations. The map takes (ℓ along the edge,
// a, b on the emitter plane) to (u, v on the receiver plane, s = arc length along the
// shadow-boundary line C(x1) on the emitter); the measure dA(x1)·dℓ(x0) is du·dv·ds in those
// coordinates, so |det ∂(u,v,s)/∂(ℓ,a,b)| is J^B exactly. Central differences in double with
// h = 1e-6 have a relative error near 1e-9; the float closed form agrees to 1e-4 relative (its
// rounding).
#include <gtest/gtest.h>

#include <random>

#include <psdr/integrators/secondary_boundary/boundary_jacobian.h>

namespace psdr {
namespace {

using D3 = glm::dvec3;

// Two unit vectors spanning the plane with normal n.
void basis(const D3& n, D3& t, D3& b) {
    t = glm::normalize(glm::cross(std::abs(n.x) < 0.9 ? D3(1, 0, 0) : D3(0, 1, 0), n));
    b = glm::cross(n, t);
}

struct Configuration {
    D3 edgeOrigin, edge;    // edge line A + ℓ·e (e unit)
    D3 emitterOrigin, n0;   // emitter plane
    D3 receiverOrigin, n1;  // receiver plane
};

struct Mapped {
    D3 x0, xB, x1;
    glm::dvec3 coordinates;  // (u, v, s)
};

Mapped sampleMap(const Configuration& c, double l, double a, double b) {
    D3 t0, b0, t1, b1;
    basis(c.n0, t0, b0);
    basis(c.n1, t1, b1);
    Mapped m;
    m.xB = c.edgeOrigin + l * c.edge;
    m.x0 = c.emitterOrigin + a * t0 + b * b0;
    const D3 w = glm::normalize(m.xB - m.x0);
    m.x1 = m.xB + w * (glm::dot(c.receiverOrigin - m.xB, c.n1) / glm::dot(w, c.n1));
    // C(x1): the emitter plane ∩ the plane through the edge line and x1; s = arc length along it.
    const D3 m1 = glm::normalize(glm::cross(c.edge, m.x1 - c.edgeOrigin));
    const D3 along = glm::normalize(glm::cross(c.n0, m1));
    m.coordinates = {glm::dot(m.x1 - c.receiverOrigin, t1), glm::dot(m.x1 - c.receiverOrigin, b1),
                     glm::dot(m.x0 - c.emitterOrigin, along)};
    return m;
}

double numericalJacobian(const Configuration& c, double l, double a, double b) {
    const double h = 1e-6;
    glm::dmat3 J;
    for (int k = 0; k < 3; ++k) {
        const D3 dk = D3(k == 0, k == 1, k == 2) * h;
        const D3 plus = sampleMap(c, l + dk.x, a + dk.y, b + dk.z).coordinates;
        const D3 minus = sampleMap(c, l - dk.x, a - dk.y, b - dk.z).coordinates;
        J[k] = (plus - minus) / (2.0 * h);
    }
    return std::abs(glm::determinant(J));
}

D3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return glm::normalize(D3(n(rng), n(rng), n(rng)));
}

TEST(BoundaryJacobian, MatchesFiniteDifferenceJacobianOfTheSamplingMap) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int checked = 0;
    for (int trial = 0; trial < 200; ++trial) {
        // Emitter above, edge in between, receiver below, with random tilts.
        Configuration c;
        c.emitterOrigin = D3(u(rng), 3.0 + u(rng) * 0.5, u(rng));
        c.n0 = glm::normalize(D3(0, -1, 0) + 0.6 * randomUnit(rng));
        c.edgeOrigin = D3(u(rng) * 0.3, 1.5 + u(rng) * 0.3, u(rng) * 0.3);
        c.edge = randomUnit(rng);
        c.receiverOrigin = D3(u(rng), u(rng) * 0.3, u(rng));
        c.n1 = glm::normalize(D3(0, 1, 0) + 0.6 * randomUnit(rng));
        const double l = 0.2 * u(rng), a = 0.5 * u(rng), b = 0.5 * u(rng);
        const Mapped m = sampleMap(c, l, a, b);
        // Keep configurations the renderer would use: emitter faces the edge point, the ray
        // reaches the receiver beyond the edge and hits its front.
        const D3 w = glm::normalize(m.xB - m.x0);
        if (glm::dot(c.n0, w) < 0.1 || glm::dot(m.x1 - m.xB, w) <= 0.05 || glm::dot(c.n1, -w) < 0.1) continue;
        if (std::abs(glm::dot(glm::normalize(glm::cross(m.xB - m.x0, c.edge)), c.n1)) > 0.95) continue;
        const double reference = numericalJacobian(c, l, a, b);
        const double closed = secondaryBoundaryJacobian(m.xB, c.edge, m.x0, c.n0, m.x1, c.n1);
        EXPECT_NEAR(closed, reference, 1e-6 * reference) << "trial " << trial;
        const float single = secondaryBoundaryJacobian(glm::vec3(m.xB), glm::vec3(c.edge), glm::vec3(m.x0),
                                                       glm::vec3(c.n0), glm::vec3(m.x1), glm::vec3(c.n1));
        EXPECT_NEAR(single, reference, 1e-4 * reference) << "trial " << trial;
        ++checked;
    }
    EXPECT_GT(checked, 50);
}

TEST(BoundaryJacobian, DegenerateConfigurationsGiveZero) {
    const glm::vec3 up(0, 1, 0);
    // The edge along the ray from x0: no plane through the edge and x0.
    EXPECT_EQ(secondaryBoundaryJacobian(glm::vec3(0, 1, 0), up, glm::vec3(0, 2, 0), -up, glm::vec3(0, 0, 0), up), 0.0f);
    // x_B on x0.
    EXPECT_EQ(secondaryBoundaryJacobian(glm::vec3(0, 1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), -up,
                                        glm::vec3(0, 0, 0), up),
              0.0f);
}

}  // namespace
}  // namespace psdr
