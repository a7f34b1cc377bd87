// Small helpers shared by the fem tests: standard meshes and a direct solve with constraints.
#pragma once

#include <gearopt/common/error.hpp>
#include <gearopt/fem/assembly.hpp>
#include <gearopt/fem/cholmod_factor.hpp>
#include <gearopt/fem/dof_map.hpp>
#include <gearopt/fem/mesher.hpp>

#include <cmath>
#include <numbers>

namespace gearopt::fem::fe_test {

/// Axis-aligned rectangle [x0, x1] × [y0, y1] meshed by nx × ny elements.
inline Mesh rectangle_mesh(double x0, double x1, double y0, double y1, int nx, int ny) {
    BlockSpec b;
    b.bottom = line_curve({x0, y0}, {x1, y0});
    b.top = line_curve({x0, y1}, {x1, y1});
    b.left = line_curve({x0, y0}, {x0, y1});
    b.right = line_curve({x1, y0}, {x1, y1});
    b.nx = nx;
    b.ny = ny;
    return mesh_block(b);
}

/// Annulus sector r1 <= r <= r2, theta0 <= theta <= theta1 [rad]: nx elements around, ny radially.
inline BlockSpec annulus_sector(double r1, double r2, double theta0, double theta1, int nx, int ny) {
    BlockSpec b;
    b.bottom = arc_curve({0, 0}, r1, theta0, theta1);
    b.top = arc_curve({0, 0}, r2, theta0, theta1);
    b.left = line_curve(r1 * Eigen::Vector2d(std::cos(theta0), std::sin(theta0)),
                        r2 * Eigen::Vector2d(std::cos(theta0), std::sin(theta0)));
    b.right = line_curve(r1 * Eigen::Vector2d(std::cos(theta1), std::sin(theta1)),
                         r2 * Eigen::Vector2d(std::cos(theta1), std::sin(theta1)));
    b.nx = nx;
    b.ny = ny;
    return b;
}

/// Full annulus welded from `sectors` Coons blocks.
inline Mesh annulus_mesh(double r1, double r2, int sectors, int nx_per_sector, int ny) {
    std::vector<Mesh> blocks;
    for (int k = 0; k < sectors; ++k) {
        const double a = 2.0 * std::numbers::pi * k / sectors;
        const double b = 2.0 * std::numbers::pi * (k + 1) / sectors;
        blocks.push_back(mesh_block(annulus_sector(r1, r2, a, b, nx_per_sector, ny)));
    }
    return weld_meshes(blocks).mesh;
}

/// Solves K u = f with the prescribed dofs; returns the full displacement vector.
inline Eigen::VectorXd solve_static(const Eigen::SparseMatrix<double>& k, const DofMap& map, const Eigen::VectorXd& f) {
    const CholmodFactor factor(map.reduce_matrix(k));
    return map.expand(factor.solve(map.reduce_load(k, f)));
}

}  // namespace gearopt::fem::fe_test
