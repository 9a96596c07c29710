#ifndef OMNI_TESTS_ALLOCATOR_REFERENCE_LEAST_SQUARES_HPP
#define OMNI_TESTS_ALLOCATOR_REFERENCE_LEAST_SQUARES_HPP

// The allocator's first solver, kept only as the tests' oracle for the fast one
// (services/allocator's PolytopeLeastSquares): the same method, refactorising [held; working]
// with a column-pivoting QR at every iteration, slow (4-8 us an iteration) but simple enough to
// trust. Both must reach the same lexicographic optimum, whose last stage (minimum norm) is
// strictly convex, so their final points must agree whatever path each took.
//
// Lexicographic least squares over a polytope, by a primal active-set method.
//
//   start(x0)               x0 must satisfy A x0 <= b
//   minimise(M1, m1)        x = argmin ||M1 x - m1||  over {A x <= b}
//   minimise(M2, m2)        x = argmin ||M2 x - m2||  over {A x <= b, M1 x = M1 x*} ...
//
// Each stage holds what the stages before it reached, which gives strict priorities: a lower
// stage can never trade away a higher one. Method (Nocedal & Wright §16.5, for a possibly
// semi-definite objective): from a feasible point, take the minimum-norm least-squares step in
// the null space of the held rows and the working set, shorten it at the first blocking
// constraint and add that one, or, when the step is zero, drop the working constraint with the
// most negative multiplier. Every iterate is feasible, so stopping at the iteration cap still
// leaves a point inside the limits, only not the optimum.
//
// Why this method: the problems are tiny (2N <= 16 unknowns, a few dozen constraints), an
// active set finishes in a handful of exact steps and reaches the optimum to rounding (the
// tests ask for 1e-6), and it warm-starts from the last cycle's answer. A blocking constraint
// always has a p with a.p > 0 while the working rows have C p = 0, so it is independent of
// them; held rows may be dependent, which the rank-revealing QR absorbs.
//
// Limits: the multipliers of a degenerate vertex come from a basic least-squares solution, so
// the method can in principle cycle there; the iteration cap bounds the cost. Storage is fixed
// at the capacities below; nothing is allocated per call.

#include <array>

#include <Eigen/Core>
#include <Eigen/QR>

#include "omni/allocator/allocation_model.hpp"

namespace omni::allocator {

class ReferenceLeastSquares {
 public:
  static constexpr int kMaxVars = kMaxInputs;
  static constexpr int kMaxConstraints = 320;
  // Objective rows, and held rows in total: a full wrench held, then one row per unknown.
  static constexpr int kMaxRows = kMaxVars + 6;
  static constexpr int kMaxWorking = kMaxVars + kMaxRows;

  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
  using ConstraintMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor,
                                         kMaxConstraints, kMaxVars>;
  using ConstraintVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConstraints, 1>;
  using RowsMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxRows, kMaxVars>;
  using RowsVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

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
