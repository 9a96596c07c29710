#ifndef OMNI_ALLOCATOR_POLYTOPE_LEAST_SQUARES_HPP
#define OMNI_ALLOCATOR_POLYTOPE_LEAST_SQUARES_HPP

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
// tests ask for 1e-6), and it can start from any feasible point. A blocking constraint
// always has a p with a.p > 0 while the working rows have C p = 0, so it is independent of
// them; held rows may be dependent, and hold() keeps only the independent ones.
//
// Cost: the normals of the held rows and the working set stay factorised (null_space_basis.hpp),
// updated by one reflection when a constraint joins and one Givens sweep when it leaves, so an
// iteration is O(n^2) instead of a fresh pivoting QR; each limit row touches one rotor's two
// unknowns, so the ratio test and the updates read two entries per row, not n.
//
// Limits: the multipliers of a degenerate vertex come from a basic least-squares solution, so
// the method can in principle cycle there; the iteration cap bounds the cost. Every limit row
// may have at most two non-zeros (the constructor checks). Storage is fixed at the capacities
// below; nothing is allocated per call.

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/QR>

#include "omni/allocator/allocation_model.hpp"
#include "omni/allocator/null_space_basis.hpp"

namespace omni::allocator {

class PolytopeLeastSquares {
 public:
  static constexpr int kMaxVars = kMaxInputs;
  static constexpr int kMaxConstraints = 320;
  // Objective rows, and held rows in total: a full wrench held, then one row per unknown.
  static constexpr int kMaxRows = kMaxVars + 6;

  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
  using ConstraintMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor,
                                         kMaxConstraints, kMaxVars>;
  using ConstraintVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConstraints, 1>;
  using RowsMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxRows, kMaxVars>;
  using RowsVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

  // A x <= b; A has as many columns as there are unknowns and at most two non-zeros a row.
  PolytopeLeastSquares(const ConstraintMatrix& a, const ConstraintVector& b);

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
  // The same as minimise(identity, zero), the minimum-norm point of what is held, without the
  // identity's n rows; as a last stage it holds nothing.
  bool minimise_norm();
  const Vector& x() const { return x_; }
  int iterations() const { return iterations_; }
  // Slack b_j - A_j x of constraint j at the current x.
  double slack(int j) const { return sparse_slack(j); }

 private:
  using Wide = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxVars>;

  // The active-set iterations of one stage: the objective is m's rows, or ||x|| when m is null.
  bool run(const RowsMatrix* m, const RowsVector* target);
  // The least-squares step in the null space, into step_.
  void rows_step(const RowsMatrix& m, const RowsVector& target);
  void norm_step();
  // Gradient of the objective at x, into gradient_.
  void rows_gradient(const RowsMatrix& m, const RowsVector& target);
  void hold(const RowsMatrix& m);
  bool add_working(int j);
  void unpark();
  double sparse_slack(int j) const {
    const auto k = static_cast<std::size_t>(j);
    return b_(j) - a0_[k] * x_(i0_[k]) - a1_[k] * x_(i1_[k]);
  }

  ConstraintMatrix a_;
  ConstraintVector b_;
  // A by rows as (column, value) pairs; a row with one non-zero repeats its column with 0.
  std::array<int, kMaxConstraints> i0_{}, i1_{};
  std::array<double, kMaxConstraints> a0_{}, a1_{}, a_norm_{};
  std::array<std::uint8_t, kMaxConstraints> in_working_{};
  // Rows marked working that the basis found dependent on it.
  std::array<int, kMaxConstraints> parked_{};
  int parked_count_ = 0;
  Vector x_;
  RowsMatrix held_;
  int held_count_ = 0;
  NullSpaceBasis basis_;
  int iterations_ = 0;

  // Scratch, sized once.
  Vector step_;
  Vector gradient_;
  Wide mz_;
  Eigen::CompleteOrthogonalDecomposition<Wide> cod_;
};

}  // namespace omni::allocator

#endif
