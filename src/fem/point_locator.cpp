// Point location in a Q9 mesh: a uniform grid of element bounding boxes narrows the candidates,
// Newton's method inverts the isoparametric map x(xi) = Σ N_a(xi) x_a (see point_locator.hpp).
#include <gearopt/fem/point_locator.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/fem/element.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace gearopt::fem {

namespace {

constexpr double kLocalTolerance = 1e-10;  // accept xi up to 1 + this (points on element edges)

// Newton inverse of the element map; nullopt if it does not converge inside the element.
std::optional<Eigen::Vector2d> inverse_map(const Eigen::Matrix<double, 2, kNodesPerElement>& x,
                                           const Eigen::Vector2d& p) {
    const double size = (x.rowwise().maxCoeff() - x.rowwise().minCoeff()).norm();
    Eigen::Vector2d xi = Eigen::Vector2d::Zero();
    for (int iter = 0; iter < 30; ++iter) {
        const ShapeValues s = q9_shape(xi(0), xi(1));
        const Eigen::Vector2d residual = x * s.n - p;
        const Eigen::Matrix2d jac = x * s.dn;
        const double det = jac.determinant();
        if (!(det > 0.0)) return std::nullopt;
        const Eigen::Vector2d step = jac.inverse() * residual;
        xi -= step;
        if (xi.cwiseAbs().maxCoeff() > 4.0) return std::nullopt;  // diverging: far outside
        if (step.norm() < 1e-14 && residual.norm() <= 1e-12 * size) break;
        if (step.norm() < 1e-15) break;
    }
    if (xi.cwiseAbs().maxCoeff() > 1.0 + kLocalTolerance) return std::nullopt;
    const ShapeValues s = q9_shape(xi(0), xi(1));
    if ((x * s.n - p).norm() > 1e-9 * size) return std::nullopt;
    return xi;
}

}  // namespace

PointLocator::PointLocator(const Mesh& mesh) : mesh_(mesh) {
    require(mesh.element_count() > 0, "PointLocator", "element count", mesh.element_count(), "> 0");
    const Eigen::Vector2d lo = mesh.nodes.rowwise().minCoeff();
    const Eigen::Vector2d hi = mesh.nodes.rowwise().maxCoeff();
    // About one element per cell on average.
    const double area = std::max((hi - lo).prod(), 1e-300);
    cell_size_ = std::sqrt(area / mesh.element_count());
    cell_size_ = std::max(cell_size_, 1e-12 * (hi - lo).norm());
    origin_ = lo - Eigen::Vector2d::Constant(cell_size_);
    cells_x_ = static_cast<int>(std::ceil((hi(0) - origin_(0)) / cell_size_)) + 2;
    cells_y_ = static_cast<int>(std::ceil((hi(1) - origin_(1)) / cell_size_)) + 2;

    // Element boxes, widened by 10 % of their size since curved Q9 edges may bulge past the nodes.
    std::vector<std::array<int, 4>> ranges(mesh.element_count());
    std::vector<int> count(static_cast<std::size_t>(cells_x_) * cells_y_ + 1, 0);
    for (int e = 0; e < mesh.element_count(); ++e) {
        const auto x = element_coordinates(mesh, e);
        const Eigen::Vector2d margin = 0.1 * (x.rowwise().maxCoeff() - x.rowwise().minCoeff());
        const Eigen::Vector2d a = x.rowwise().minCoeff() - margin;
        const Eigen::Vector2d b = x.rowwise().maxCoeff() + margin;
        const auto cell = [&](double v, double o, int n) {
            return std::clamp(static_cast<int>(std::floor((v - o) / cell_size_)), 0, n - 1);
        };
        ranges[e] = {cell(a(0), origin_(0), cells_x_), cell(b(0), origin_(0), cells_x_),
                     cell(a(1), origin_(1), cells_y_), cell(b(1), origin_(1), cells_y_)};
        for (int j = ranges[e][2]; j <= ranges[e][3]; ++j)
            for (int i = ranges[e][0]; i <= ranges[e][1]; ++i) ++count[j * cells_x_ + i + 1];
    }
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    cell_start_ = count;
    cell_elements_.resize(count.back());
    for (int e = 0; e < mesh.element_count(); ++e) {
        for (int j = ranges[e][2]; j <= ranges[e][3]; ++j)
            for (int i = ranges[e][0]; i <= ranges[e][1]; ++i) cell_elements_[count[j * cells_x_ + i]++] = e;
    }
}

std::optional<PointWeights> PointLocator::try_locate(const Eigen::Vector2d& p) const {
    if (!p.allFinite()) return std::nullopt;
    const double fi = std::floor((p(0) - origin_(0)) / cell_size_);
    const double fj = std::floor((p(1) - origin_(1)) / cell_size_);
    if (fi < 0 || fj < 0 || fi >= cells_x_ || fj >= cells_y_) return std::nullopt;
    const int c = static_cast<int>(fj) * cells_x_ + static_cast<int>(fi);
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const int e = cell_elements_[k];
        const auto xi = inverse_map(element_coordinates(mesh_, e), p);
        if (!xi) continue;
        PointWeights w;
        w.element = e;
        w.local = xi->cwiseMax(-1.0).cwiseMin(1.0);
        w.nodes = mesh_.elements[e];
        const ShapeValues s = q9_shape(w.local(0), w.local(1));
        for (int a = 0; a < kNodesPerElement; ++a) w.weights[a] = s.n(a);
        return w;
    }
    return std::nullopt;
}

PointWeights PointLocator::locate(const Eigen::Vector2d& p) const {
    if (auto w = try_locate(p)) return *w;
    std::ostringstream value;
    value.precision(12);
    value << "(" << p(0) << ", " << p(1) << ")";
    throw input_error("PointLocator::locate", "point", value.str(), "a point inside the mesh");
}

Eigen::Vector2d interpolate(const PointWeights& at, const Eigen::Ref<const Eigen::VectorXd>& u_full) {
    Eigen::Vector2d u = Eigen::Vector2d::Zero();
    for (int a = 0; a < kNodesPerElement; ++a) {
        if (at.nodes[a] < 0 || dof_index(at.nodes[a], 1) >= u_full.size()) {
            throw input_error("interpolate", "node", at.nodes[a],
                              "a node of u_full (size " + std::to_string(u_full.size()) + ")");
        }
        u += at.weights[a] * u_full.segment<2>(dof_index(at.nodes[a], 0));
    }
    return u;
}

}  // namespace gearopt::fem
