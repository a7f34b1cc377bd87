// Exactness of the Q9 element: quadrature, shape functions, rigid-body modes and the patch test on a
// distorted mesh with curved edges.
#include "fem_test_support.hpp"

#include <gearopt/fem/element.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace gearopt::fem;

namespace {

// A curved, distorted 4 × 3 block: curved bottom and right sides, interior nodes moved at random.
Mesh distorted_mesh() {
    BlockSpec b;
    b.bottom = [](double s) -> Eigen::Vector2d { return {4.0 * s, 0.3 * std::sin(std::numbers::pi * s)}; };
    b.top = line_curve({-0.5, 3.0}, {4.0, 3.4});
    b.left = line_curve({0.0, 0.0}, {-0.5, 3.0});
    b.right = [](double t) -> Eigen::Vector2d { return {4.0 + 0.4 * std::sin(std::numbers::pi * t), 3.4 * t}; };
    b.nx = 4;
    b.ny = 3;
    Mesh mesh = mesh_block(b);
    const std::vector<int> boundary = edge_nodes(boundary_edges(mesh));
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> shift(-0.12, 0.12);  // elements are about 1 mm
    for (int n = 0; n < mesh.node_count(); ++n) {
        if (std::binary_search(boundary.begin(), boundary.end(), n)) continue;
        mesh.nodes(0, n) += shift(rng);
        mesh.nodes(1, n) += shift(rng);
    }
    return mesh;
}

const PlaneStrainMaterial kSteel{206000.0, 0.3};

}  // namespace

TEST_CASE("Gauss-Legendre rules integrate polynomials of degree 2n-1 exactly", "[fem][exact]") {
    for (int n = 1; n <= 12; ++n) {
        const GaussRule rule = gauss_legendre(n);
        for (int degree = 0; degree <= 2 * n - 1; ++degree) {
            double sum = 0.0;
            for (int q = 0; q < n; ++q) sum += rule.weights[q] * std::pow(rule.points[q], degree);
            const double exact = degree % 2 == 1 ? 0.0 : 2.0 / (degree + 1);
            REQUIRE(sum == Approx(exact).margin(1e-14));
        }
    }
    REQUIRE_THROWS_AS(gauss_legendre(0), gearopt::InputError);
}

TEST_CASE("Q9 shape functions: Kronecker delta at the nodes, partition of unity", "[fem][exact]") {
    const auto& xi = q9_node_coordinates();
    for (int a = 0; a < kNodesPerElement; ++a) {
        const ShapeValues s = q9_shape(xi[a](0), xi[a](1));
        for (int b = 0; b < kNodesPerElement; ++b) REQUIRE(s.n(b) == Approx(a == b ? 1.0 : 0.0).margin(1e-15));
    }
    const ShapeValues s = q9_shape(0.37, -0.81);
    REQUIRE(s.n.sum() == Approx(1.0).epsilon(1e-15));
    REQUIRE(std::abs(s.dn.col(0).sum()) < 1e-14);
    REQUIRE(std::abs(s.dn.col(1).sum()) < 1e-14);
}

TEST_CASE("Material validation names the field", "[fem][exact]") {
    REQUIRE_THROWS_WITH(PlaneStrainMaterial({206000.0, 0.5}).validate(), Catch::Contains("poisson_ratio"));
    REQUIRE_THROWS_WITH(PlaneStrainMaterial({-1.0, 0.3}).validate(), Catch::Contains("youngs_modulus"));
}

TEST_CASE("Rigid-body modes are in the null space of the unconstrained stiffness", "[fem][exact]") {
    const Mesh mesh = distorted_mesh();
    REQUIRE(mesh_quality(mesh).min_scaled_jacobian > 0.3);
    const Eigen::SparseMatrix<double> k = assemble_stiffness(mesh, kSteel);
    REQUIRE((Eigen::SparseMatrix<double>(k.transpose()) - k).norm() <= 1e-14 * k.norm());
    const Eigen::Index n = mesh.node_count();
    Eigen::MatrixXd modes = Eigen::MatrixXd::Zero(2 * n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
        modes(2 * i, 0) = 1.0;
        modes(2 * i + 1, 1) = 1.0;
        modes(2 * i, 2) = -mesh.nodes(1, i);  // infinitesimal rotation about the origin
        modes(2 * i + 1, 2) = mesh.nodes(0, i);
    }
    for (int m = 0; m < 3; ++m) {
        const double residual = (k * modes.col(m)).norm() / (k.norm() * modes.col(m).norm());
        INFO("mode " << m << ": |K r| / (|K| |r|) = " << residual);
        REQUIRE(residual < 1e-14);
    }
    // A non-rigid field is not in the null space (the check above can fail).
    Eigen::VectorXd stretch = Eigen::VectorXd::Zero(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) stretch(2 * i) = mesh.nodes(0, i);
    REQUIRE((k * stretch).norm() / (k.norm() * stretch.norm()) > 1e-3);
}

TEST_CASE("Patch test: a linear field on a distorted curved mesh is reproduced exactly", "[fem][exact]") {
    const Mesh mesh = distorted_mesh();
    const auto exact = [](const Eigen::Vector2d& x) -> Eigen::Vector2d {
        return {1e-3 * (1.0 + 2.0 * x(0) + 3.0 * x(1)), 1e-3 * (-1.0 + 0.5 * x(0) - 1.5 * x(1))};
    };
    const Eigen::Vector3d strain(2e-3, -1.5e-3, 3.5e-3);  // eps_xx, eps_yy, gamma_xy of `exact`
    const Eigen::Vector3d stress = kSteel.elasticity() * strain;

    const std::vector<int> boundary = edge_nodes(boundary_edges(mesh));
    const DofMap map(mesh.dof_count(), prescribe_nodes(mesh, boundary, exact));
    const Eigen::SparseMatrix<double> k = assemble_stiffness(mesh, kSteel);
    const Eigen::VectorXd u = fe_test::solve_static(k, map, Eigen::VectorXd::Zero(mesh.dof_count()));

    double max_u = 0.0, max_error = 0.0;
    int interior = 0;
    for (int n = 0; n < mesh.node_count(); ++n) {
        if (std::binary_search(boundary.begin(), boundary.end(), n)) continue;
        ++interior;
        const Eigen::Vector2d ue = exact(mesh.nodes.col(n));
        max_u = std::max(max_u, ue.cwiseAbs().maxCoeff());
        max_error = std::max(max_error, (u.segment<2>(2 * n) - ue).cwiseAbs().maxCoeff());
    }
    REQUIRE(interior == 7 * 5);
    INFO("max interior displacement error / max |u| = " << max_error / max_u);
    REQUIRE(max_error / max_u < 1e-10);

    const GaussRule rule = gauss_legendre(3);
    double max_stress_error = 0.0;
    for (int e = 0; e < mesh.element_count(); ++e) {
        for (double xi : rule.points) {
            for (double eta : rule.points) {
                const Eigen::Vector3d s = element_stress(element_coordinates(mesh, e), kSteel.elasticity(),
                                                         element_displacements(mesh, e, u), xi, eta, e);
                max_stress_error = std::max(max_stress_error, (s - stress).cwiseAbs().maxCoeff());
            }
        }
    }
    INFO("max stress error / max |sigma| = " << max_stress_error / stress.cwiseAbs().maxCoeff());
    REQUIRE(max_stress_error / stress.cwiseAbs().maxCoeff() < 1e-10);
}

TEST_CASE("An inverted element is reported by index", "[fem][extreme]") {
    Mesh mesh = fe_test::rectangle_mesh(0, 4, 0, 1, 4, 1);
    std::swap(mesh.elements[2][1], mesh.elements[2][0]);  // corner swap folds element 2
    std::swap(mesh.elements[2][3], mesh.elements[2][2]);
    std::swap(mesh.elements[2][5], mesh.elements[2][7]);
    REQUIRE(mesh_quality(mesh).worst_element == 2);
    REQUIRE(mesh_quality(mesh).min_scaled_jacobian <= 0.0);
    REQUIRE_THROWS_AS(assemble_stiffness(mesh, kSteel), gearopt::NumericalError);
    REQUIRE_THROWS_WITH(assemble_stiffness(mesh, kSteel), Catch::Contains("element 2 "));
}
