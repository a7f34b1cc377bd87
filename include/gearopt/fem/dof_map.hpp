// Dirichlet constraints by elimination. The dofs split into free (unknown) and prescribed ones;
// K u = f becomes K_ff u_f = f_f - K_fc u_c, and u is rebuilt from u_f and the prescribed u_c.
#pragma once

#include <gearopt/fem/mesh.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <vector>

namespace gearopt::fem {

/// Prescribed value [mm] of one global dof.
struct PrescribedDof {
    int dof = -1;
    double value = 0.0;
};

/// Both components of each node fixed at zero (clamped).
std::vector<PrescribedDof> clamp_nodes(const std::vector<int>& nodes);
/// Both components of each node set to `displacement(position)` [mm].
std::vector<PrescribedDof> prescribe_nodes(const Mesh& mesh, const std::vector<int>& nodes,
                                           const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& displacement);

/// Map between the full dof numbering (0 .. full_size) and the free dofs (0 .. free_size).
class DofMap {
public:
    DofMap() = default;
    /// Throws InputError for a dof outside [0, full_size) or one dof prescribed twice with two values.
    DofMap(int full_size, const std::vector<PrescribedDof>& prescribed);

    int full_size() const { return static_cast<int>(full_to_free_.size()); }
    int free_size() const { return static_cast<int>(free_to_full_.size()); }
    /// Free index of a full dof, or -1 if it is prescribed.
    int free_index(int full_dof) const { return full_to_free_.at(full_dof); }
    /// Full index of each free dof (increasing).
    const std::vector<int>& free_dofs() const { return free_to_full_; }
    /// Full-size vector holding the prescribed values, zero at free dofs [mm].
    const Eigen::VectorXd& prescribed_values() const { return prescribed_; }

    /// K_ff (free_size²) of a full_size² matrix.
    Eigen::SparseMatrix<double> reduce_matrix(const Eigen::SparseMatrix<double>& k) const;
    /// Right-hand sides f_f - K_fc u_c of full_size × m loads `f` (one load case per column).
    Eigen::MatrixXd reduce_load(const Eigen::SparseMatrix<double>& k, const Eigen::MatrixXd& f) const;
    /// Full-size displacements of free_size × m solutions: free values scattered, prescribed values
    /// (the same for every column) filled in.
    Eigen::MatrixXd expand(const Eigen::MatrixXd& u_free) const;

private:
    std::vector<int> full_to_free_;
    std::vector<int> free_to_full_;
    Eigen::VectorXd prescribed_;
    bool has_nonzero_values_ = false;
};

}  // namespace gearopt::fem
