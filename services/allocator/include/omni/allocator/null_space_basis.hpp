#ifndef OMNI_ALLOCATOR_NULL_SPACE_BASIS_HPP
#define OMNI_ALLOCATOR_NULL_SPACE_BASIS_HPP

// The QR factorisation [c_0 ... c_{r-1}] = Q [R; 0] of an active set's normals, kept up to date
// as normals come and go instead of being recomputed: appending one is a Householder reflection
// of Q's trailing columns (O(n^2)), removing one is a sweep of Givens rotations over the columns
// after it. Q's trailing n - r columns are then an orthonormal basis Z of the directions that
// keep every active row, which is what an active-set step moves in.
//
// Sizes are fixed at kMaxInputs (16 unknowns); nothing is allocated after construction.

#include <array>
#include <cstdint>

#include "omni/allocator/allocation_model.hpp"

namespace omni::allocator {

class NullSpaceBasis {
 public:
  static constexpr int kMax = kMaxInputs;

  // Q = I over n unknowns, no columns.
  void reset(int n);
  int dim() const { return n_; }
  int rank() const { return r_; }
  // The caller's tag of active column k (which row it is).
  int tag(int k) const { return tags_[static_cast<std::size_t>(k)]; }

  // Appends a (dense, or with at most two non-zeros) unless its part outside the current span is
  // at most `tolerance` times its norm; returns whether it was appended.
  bool append(const double* a, int tag, double tolerance);
  bool append_sparse(int i0, double a0, int i1, double a1, int tag, double tolerance);
  // Removes active column k; the later ones move down by one.
  void remove(int k);

  // Column j of Q (j >= rank() for the null space).
  const double* q(int j) const { return &q_[static_cast<std::size_t>(j * kMax)]; }
  // Coefficients of v in the active columns, for v in their span (R lambda = Q1^T v).
  void coefficients(const double* v, double* lambda) const;

 private:
  bool append_projected(std::array<double, kMax>& w, double norm, int tag, double tolerance);
  double& qe(int row, int col) { return q_[static_cast<std::size_t>(col * kMax + row)]; }
  double& re(int row, int col) { return tri_[static_cast<std::size_t>(col * kMax + row)]; }
  double re(int row, int col) const { return tri_[static_cast<std::size_t>(col * kMax + row)]; }

  int n_ = 0;
  int r_ = 0;
  alignas(64) std::array<double, kMax * kMax> q_{};    // column-major
  alignas(64) std::array<double, kMax * kMax> tri_{};  // column-major, upper triangular r x r
  std::array<int, kMax> tags_{};
};

}  // namespace omni::allocator

#endif
