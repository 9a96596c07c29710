#ifndef OMNI_TESTS_ALLOCATOR_REFERENCE_LEAST_SQUARES_HPP
#define OMNI_TESTS_ALLOCATOR_REFERENCE_LEAST_SQUARES_HPP

// The allocator's first solver, kept only as the tests' oracle for the fast one
// (services/allocator's PolytopeLeastSquares): the same method, refactorising [held; working]
// with a column-pivoting QR at every iteration, slow (4-8 us an iteration) but simple enough to
// trust. Both must reach the same lexicographic optimum, whose last stage (minimum norm) is
// strictly convex, so their final points must agree whatever path each took.
//
// Same interface, stages and constraint model as PolytopeLeastSquares (see its header for the
// method), and its capacities and types, so the tests hand one solver's problem to the other.
// Unlike it, this one keeps the working set from the last solve when start() is called, and
// absorbs dependent held rows in its rank-revealing QR.

#include <array>

#include <Eigen/Core>
#include <Eigen/QR>

#include "omni/allocator/polytope_least_squares.hpp"

namespace omni::allocator {

class ReferenceLeastSquares {
 public:
  using Fast = PolytopeLeastSquares;
  static constexpr int kMaxVars = Fast::kMaxVars;
  static constexpr int kMaxConstraints = Fast::kMaxConstraints;
  static constexpr int kMaxRows = Fast::kMaxRows;
  static constexpr int kMaxWorking = kMaxVars + kMaxRows;

  using Vector = Fast::Vector;
  using ConstraintMatrix = Fast::ConstraintMatrix;
  using ConstraintVector = Fast::ConstraintVector;
  using RowsMatrix = Fast::RowsMatrix;
  using RowsVector = Fast::RowsVector;

  // A x <= b; A has as many columns as there are unknowns.
  ReferenceLeastSquares(const ConstraintMatrix& a, const ConstraintVector& b);

  int var_count() const { return static_cast<int>(a_.cols()); }
  int constraint_count() const { return static_cast<int>(a_.rows()); }
  const ConstraintMatrix& a() const { return a_; }
  const ConstraintVector& b() const { return b_; }

  // Largest violation max(A x - b), <= 0 inside.
  double violation(const Vector& x) const;

  // Begins a new lexicographic solve at x0 (feasible), with no held rows; keeps those working
  // constraints of the last solve that are still active at x0.
  void start(const Vector& x0);
  // One stage; returns false if it stopped at the iteration cap (x is still feasible).
  bool minimise(const RowsMatrix& m, const RowsVector& target);
  const Vector& x() const { return x_; }
  int iterations() const { return iterations_; }
  // Slack b_j - A_j x of constraint j at the current x.
  double slack(int j) const { return b_(j) - a_.row(j).dot(x_); }

 private:
  using Basis = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxWorking>;
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
  using Multipliers = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWorking, 1>;

  void build_working_basis();
  int basis_rank();
  void hold(const RowsMatrix& m);

  ConstraintMatrix a_;
  ConstraintVector b_;
  Vector x_;
  RowsMatrix held_;
  int held_count_ = 0;
  std::array<int, kMaxVars> working_{};
  int working_count_ = 0;
  std::array<bool, kMaxConstraints> in_working_{};
  int iterations_ = 0;

  // Scratch, sized once.
  Basis ct_;
  Eigen::ColPivHouseholderQR<Basis> qr_;
  Square q_;
  RowsMatrix mz_;
  Eigen::CompleteOrthogonalDecomposition<RowsMatrix> cod_;
};

}  // namespace omni::allocator

#endif
