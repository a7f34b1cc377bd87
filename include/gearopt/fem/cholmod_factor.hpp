// Sparse Cholesky factorization of a symmetric positive-definite matrix by CHOLMOD (SuiteSparse),
// owned by one RAII class. Two phases: construct (symbolic analysis with fill-reducing ordering,
// then numeric factorization, once), then solve for any number of right-hand sides.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace gearopt::fem {

class CholmodFactor {
public:
    /// Factorizes the n × n matrix `a`; only its upper triangle is read (a full symmetric matrix is
    /// fine). Throws InputError if `a` is not square, NumericalError if it is not positive
    /// definite: CHOLMOD meets a non-positive pivot (the message gives the column), or the pivot
    /// ratio min/max of the factor's diagonal, squared, is below `min_pivot_ratio` (a matrix that is
    /// singular in exact arithmetic, e.g. a stiffness without supports, often ends with tiny
    /// positive pivots from rounding).
    explicit CholmodFactor(const Eigen::SparseMatrix<double>& a, double min_pivot_ratio = 1e-14);
    ~CholmodFactor();
    CholmodFactor(CholmodFactor&&) noexcept;
    CholmodFactor& operator=(CholmodFactor&&) noexcept;
    CholmodFactor(const CholmodFactor&) = delete;
    CholmodFactor& operator=(const CholmodFactor&) = delete;

    int size() const;
    /// Solution X of A X = B for n × m `b` (all columns in one CHOLMOD call, BLAS-3 in the
    /// supernodal case). Throws InputError if b.rows() != size(), NumericalError if CHOLMOD fails.
    /// Thread safety: each call uses its own CHOLMOD workspace and only reads the factor, so several
    /// threads may call solve on the same object at once.
    Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

    /// (min diag L / max diag L)² — CHOLMOD's rough reciprocal condition estimate.
    double pivot_ratio() const;
    /// Number of nonzeros of the factor L (fill).
    double factor_nonzeros() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gearopt::fem
