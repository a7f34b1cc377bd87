// Q9 plane-strain element: shape functions, Gauss rules, stiffness and stress (see element.hpp).
#include <gearopt/fem/element.hpp>

#include <gearopt/common/error.hpp>

#include <Eigen/LU>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace gearopt::fem {

void PlaneStrainMaterial::validate() const {
    require(youngs_modulus > 0.0 && std::isfinite(youngs_modulus), "PlaneStrainMaterial", "youngs_modulus",
            youngs_modulus, "E > 0");
    require(poisson_ratio > -1.0 && poisson_ratio < 0.5, "PlaneStrainMaterial", "poisson_ratio", poisson_ratio,
            "-1 < nu < 0.5");
}

Eigen::Matrix3d PlaneStrainMaterial::elasticity() const {
    validate();
    const double e = youngs_modulus;
    const double nu = poisson_ratio;
    const double lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    const double mu = e / (2.0 * (1.0 + nu));
    Eigen::Matrix3d d;
    d << lambda + 2.0 * mu, lambda, 0.0,  //
        lambda, lambda + 2.0 * mu, 0.0,   //
        0.0, 0.0, mu;
    return d;
}

namespace {

// (P_n(x), P_n'(x)) by the three-term recurrence.
std::pair<double, double> legendre(int n, double x) {
    double p0 = 1.0;
    double p1 = x;
    for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    return {p1, n * (x * p1 - p0) / (x * x - 1.0)};
}

}  // namespace

GaussRule gauss_legendre(int n) {
    require(n >= 1 && n <= 64, "gauss_legendre", "n", n, "1 <= n <= 64");
    GaussRule rule;
    rule.points.resize(n);
    rule.weights.resize(n);
    // Newton on P_n from the usual cosine initial guess; the roots are symmetric about 0.
    for (int i = 0; i < (n + 1) / 2; ++i) {
        double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
        for (int iter = 0; iter < 100; ++iter) {
            const auto [p, dp] = legendre(n, x);
            const double dx = p / dp;
            x -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        const double dp = legendre(n, x).second;
        const double w = 2.0 / ((1.0 - x * x) * dp * dp);
        rule.points[i] = -x;
        rule.points[n - 1 - i] = x;
        rule.weights[i] = w;
        rule.weights[n - 1 - i] = w;
    }
    if (n % 2 == 1) rule.points[n / 2] = 0.0;
    return rule;
}

namespace {

// Position (0, 1, 2 for -1, 0, 1) of each Q9 node along xi and along eta.
constexpr std::array<int, kNodesPerElement> kIx = {0, 2, 2, 0, 1, 2, 1, 0, 1};
constexpr std::array<int, kNodesPerElement> kIy = {0, 0, 2, 2, 0, 1, 2, 1, 1};

Eigen::Vector3d lagrange3(double t) { return {0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0)}; }
Eigen::Vector3d lagrange3_derivative(double t) { return {t - 0.5, -2.0 * t, t + 0.5}; }

// Shape data at the 3×3 Gauss points, computed once.
struct GaussData {
    std::array<ShapeValues, 9> shape;
    std::array<double, 9> weight;
};

const GaussData& gauss_3x3() {
    static const GaussData data = [] {
        GaussData g;
        const GaussRule rule = gauss_legendre(3);
        for (int j = 0; j < 3; ++j) {
            for (int i = 0; i < 3; ++i) {
                g.shape[3 * j + i] = q9_shape(rule.points[i], rule.points[j]);
                g.weight[3 * j + i] = rule.weights[i] * rule.weights[j];
            }
        }
        return g;
    }();
    return data;
}

[[noreturn]] void throw_bad_jacobian(int element_index, double det_j) {
    throw NumericalError("element_stiffness: element " + std::to_string(element_index) +
                         " has det J = " + std::to_string(det_j) + " <= 0 (inverted or degenerate element)");
}

// 3×18 strain-displacement matrix; returns det J.
double strain_displacement(const Eigen::Matrix<double, 2, kNodesPerElement>& x, const ShapeValues& s,
                           Eigen::Matrix<double, 3, kDofsPerElement>& b) {
    const Eigen::Matrix2d jac = x * s.dn;  // [dx/dxi dx/deta; dy/dxi dy/deta]
    const double det_j = jac.determinant();
    if (!(det_j > 0.0)) return det_j;
    const Eigen::Matrix<double, kNodesPerElement, 2> g = s.dn * jac.inverse();  // dN/dx, dN/dy
    b.setZero();
    for (int a = 0; a < kNodesPerElement; ++a) {
        b(0, 2 * a) = g(a, 0);
        b(1, 2 * a + 1) = g(a, 1);
        b(2, 2 * a) = g(a, 1);
        b(2, 2 * a + 1) = g(a, 0);
    }
    return det_j;
}

}  // namespace

ShapeValues q9_shape(double xi, double eta) {
    const Eigen::Vector3d lx = lagrange3(xi);
    const Eigen::Vector3d ly = lagrange3(eta);
    const Eigen::Vector3d dlx = lagrange3_derivative(xi);
    const Eigen::Vector3d dly = lagrange3_derivative(eta);
    ShapeValues s;
    for (int a = 0; a < kNodesPerElement; ++a) {
        s.n(a) = lx(kIx[a]) * ly(kIy[a]);
        s.dn(a, 0) = dlx(kIx[a]) * ly(kIy[a]);
        s.dn(a, 1) = lx(kIx[a]) * dly(kIy[a]);
    }
    return s;
}

const std::array<Eigen::Vector2d, kNodesPerElement>& q9_node_coordinates() {
    static const std::array<Eigen::Vector2d, kNodesPerElement> xi = [] {
        std::array<Eigen::Vector2d, kNodesPerElement> c;
        for (int a = 0; a < kNodesPerElement; ++a) c[a] = {kIx[a] - 1.0, kIy[a] - 1.0};
        return c;
    }();
    return xi;
}

Eigen::Vector3d edge_shape(double zeta) { return lagrange3(zeta); }
Eigen::Vector3d edge_shape_derivative(double zeta) { return lagrange3_derivative(zeta); }

ElementMatrix element_stiffness(const Eigen::Matrix<double, 2, kNodesPerElement>& x, const Eigen::Matrix3d& d,
                                int element_index) {
    const GaussData& gauss = gauss_3x3();
    ElementMatrix k = ElementMatrix::Zero();
    Eigen::Matrix<double, 3, kDofsPerElement> b;
    for (int q = 0; q < 9; ++q) {
        const double det_j = strain_displacement(x, gauss.shape[q], b);
        if (!(det_j > 0.0)) throw_bad_jacobian(element_index, det_j);
        const Eigen::Matrix<double, 3, kDofsPerElement> db = (gauss.weight[q] * det_j) * (d * b);
        k.noalias() += b.transpose() * db;
    }
    return k;
}

Eigen::Vector3d element_stress(const Eigen::Matrix<double, 2, kNodesPerElement>& x, const Eigen::Matrix3d& d,
                               const ElementVector& u, double xi, double eta, int element_index) {
    Eigen::Matrix<double, 3, kDofsPerElement> b;
    const double det_j = strain_displacement(x, q9_shape(xi, eta), b);
    if (!(det_j > 0.0)) throw_bad_jacobian(element_index, det_j);
    return d * (b * u);
}

ElementVector element_displacements(const Mesh& mesh, int element, const Eigen::VectorXd& u_full) {
    if (u_full.size() != mesh.dof_count()) {
        throw input_error("element_displacements", "u_full.size()", u_full.size(),
                          "== mesh.dof_count() = " + std::to_string(mesh.dof_count()));
    }
    ElementVector u;
    const auto& nodes = mesh.elements.at(element);
    for (int a = 0; a < kNodesPerElement; ++a) {
        u(2 * a) = u_full(dof_index(nodes[a], 0));
        u(2 * a + 1) = u_full(dof_index(nodes[a], 1));
    }
    return u;
}

}  // namespace gearopt::fem
