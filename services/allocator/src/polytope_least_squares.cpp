#include "omni/allocator/polytope_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni::allocator {

namespace {
// Sliding along the thrust circle's chords takes one iteration per chord and rotor.
constexpr int kMaxIterations = 250;
// Rank decisions on unit-scale rows (B's entries are metres or 1, constraint normals are unit).
constexpr double kRankThreshold = 1e-10;
// A blocking row whose part outside the working span is below this share of its norm is taken
// as implied by the working set (parked, not factorised). Exactly dependent sets are common
// (symmetric airframes) and the vehicle files give positions to 9 digits, which leaves such
// sets independent by about 1e-10: factorising one of those makes R near-singular and the
// multipliers noise (1e9), and the stage then stops short of its optimum.
constexpr double kBlockingIndependence = 1e-9;
}  // namespace

PolytopeLeastSquares::PolytopeLeastSquares(const ConstraintMatrix& a, const ConstraintVector& b)
    : a_(a), b_(b), cod_(kMaxRows, a.cols()) {
  if (a.rows() != b.rows() || a.cols() < 1 || a.cols() > kMaxVars) {
    throw std::invalid_argument("PolytopeLeastSquares: A and b do not match");
  }
  for (int j = 0; j < a.rows(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    int found = 0;
    for (int c = 0; c < a.cols(); ++c) {
      if (a(j, c) == 0.0) continue;
      if (found == 2) throw std::invalid_argument("PolytopeLeastSquares: a row has three entries");
      (found == 0 ? i0_[k] : i1_[k]) = c;
      (found == 0 ? a0_[k] : a1_[k]) = a(j, c);
      ++found;
    }
    if (found < 2) {
      i1_[k] = i0_[k];
      a1_[k] = 0.0;
    }
    a_norm_[k] = std::hypot(a0_[k], a1_[k]);
  }
  const auto n = a.cols();
  x_.setZero(n);
  held_.resize(kMaxRows, n);
  step_.setZero(n);
  gradient_.setZero(n);
  mz_.resize(kMaxRows, n);
  cod_.setThreshold(kRankThreshold);
  basis_.reset(static_cast<int>(n));
}

double PolytopeLeastSquares::violation(const Vector& x) const {
  return (a_ * x - b_).maxCoeff();
}

void PolytopeLeastSquares::start(const Vector& x0) {
  x_ = x0;
  held_count_ = 0;
  iterations_ = 0;
  // Keep the constraints still active at x0: from the last cycle's answer they are usually the
  // working set this cycle ends with, which saves most iterations. A subset of an independent
  // set stays independent once the held rows are gone.
  std::array<int, NullSpaceBasis::kMax> kept;
  int count = 0;
  for (int k = 0; k < basis_.rank(); ++k) {
    const int j = basis_.tag(k);
    if (j >= 0 && sparse_slack(j) <= 1e-9 * (1.0 + std::abs(b_(j)))) {
      kept[static_cast<std::size_t>(count++)] = j;
    }
  }
  in_working_.fill(0);
  parked_count_ = 0;
  basis_.reset(var_count());
  for (int k = 0; k < count; ++k) add_working(kept[static_cast<std::size_t>(k)]);
}

bool PolytopeLeastSquares::add_working(int j) {
  const auto k = static_cast<std::size_t>(j);
  // Marked either way: a row the basis finds dependent is implied by the working set, so it
  // cannot block a step in its null space while that set stays (parked until a drop).
  in_working_[k] = 1;
  if (basis_.append_sparse(i0_[k], a0_[k], i1_[k], a1_[k], j, kBlockingIndependence)) return true;
  parked_[static_cast<std::size_t>(parked_count_++)] = j;
  return false;
}

void PolytopeLeastSquares::unpark() {
  // Implied only while the working set stays as it was: back to the ratio test.
  for (int k = 0; k < parked_count_; ++k)
    in_working_[static_cast<std::size_t>(parked_[static_cast<std::size_t>(k)])] = 0;
  parked_count_ = 0;
}

bool PolytopeLeastSquares::minimise(const RowsMatrix& m, const RowsVector& target) {
  if (m.cols() != var_count() || m.rows() != target.rows() || held_count_ + m.rows() > kMaxRows) {
    throw std::invalid_argument("PolytopeLeastSquares::minimise: bad stage shape");
  }
  const bool converged = run(&m, &target);
  hold(m);
  return converged;
}

bool PolytopeLeastSquares::minimise_norm() {
  return run(nullptr, nullptr);
}

namespace {
double dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

// Minimum-norm c of min ||W c - rho|| for W of one or two rows (every priority stage), by
// Gram-Schmidt on the rows, the longer first, with the COD's relative rank test: a pivoting
// QR of a 2 x f matrix costs more than the rest of an iteration.
void small_min_norm(std::array<std::array<double, kMaxInputs>, 2>& w, int rows, int f,
                    std::array<double, 2> rho, double* c) {
  std::array<double, 2> norm2 = {dot(w[0].data(), w[0].data(), f), 0.0};
  if (rows == 2) norm2[1] = dot(w[1].data(), w[1].data(), f);
  if (rows == 2 && norm2[1] > norm2[0]) {
    std::swap(w[0], w[1]);
    std::swap(norm2[0], norm2[1]);
    std::swap(rho[0], rho[1]);
  }
  const double l00 = std::sqrt(norm2[0]);
  double* q0 = w[0].data();
  for (int i = 0; i < f; ++i) q0[i] /= l00;
  if (rows == 1) {
    for (int i = 0; i < f; ++i) c[i] = q0[i] * rho[0] / l00;
    return;
  }
  // Second row: its part along q0, and the rest (twice, for orthogonality to rounding).
  double* q1 = w[1].data();
  double l10 = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    const double along = dot(q1, q0, f);
    l10 += along;
    for (int i = 0; i < f; ++i) q1[i] -= along * q0[i];
  }
  const double l11 = std::sqrt(dot(q1, q1, f));
  if (l11 <= kRankThreshold * l00) {
    // Rank one, W = [l00; l10] q0^T: the least-squares multiple of q0.
    const double y = (l00 * rho[0] + l10 * rho[1]) / (l00 * l00 + l10 * l10);
    for (int i = 0; i < f; ++i) c[i] = y * q0[i];
    return;
  }
  const double y0 = rho[0] / l00;
  const double y1 = (rho[1] - l10 * y0) / l11;
  for (int i = 0; i < f; ++i) c[i] = y0 * q0[i] + y1 * q1[i] / l11;
}
}  // namespace

void PolytopeLeastSquares::rows_step(const RowsMatrix& m, const RowsVector& target) {
  const int n = var_count();
  const int r = basis_.rank();
  const int free = n - r;
  step_.setZero();
  if (free == 0) return;
  const auto rows = static_cast<int>(m.rows());
  std::array<std::array<double, kMaxVars>, 2> small;
  if (rows > 2) mz_.resize(rows, free);
  double largest = 0.0;
  for (int c = 0; c < free; ++c) {
    const double* z = basis_.q(r + c);
    for (int i = 0; i < rows; ++i) {
      const double s = dot(m.row(i).data(), z, n);
      if (rows > 2) {
        mz_(i, c) = s;
      } else {
        small[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] = s;
      }
      largest = std::max(largest, std::abs(s));
    }
  }
  // The stage's rows are all implied by the active ones: nothing left to move.
  if (largest <= kRankThreshold * (1.0 + m.cwiseAbs().maxCoeff())) return;
  std::array<double, kMaxVars> coeffs;
  if (rows <= 2) {
    std::array<double, 2> residual{};
    for (int i = 0; i < rows; ++i) {
      residual[static_cast<std::size_t>(i)] = target(i) - dot(m.row(i).data(), x_.data(), n);
    }
    small_min_norm(small, rows, free, residual, coeffs.data());
  } else {
    cod_.compute(mz_);
    const RowsVector residual = target - m * x_;
    const Vector solved = cod_.solve(residual);
    for (int c = 0; c < free; ++c) coeffs[static_cast<std::size_t>(c)] = solved(c);
  }
  for (int c = 0; c < free; ++c) {
    const double* z = basis_.q(r + c);
    const double w = coeffs[static_cast<std::size_t>(c)];
    for (int l = 0; l < n; ++l) step_(l) += w * z[l];
  }
}

void PolytopeLeastSquares::norm_step() {
  const int n = var_count();
  step_.setZero();
  for (int c = basis_.rank(); c < n; ++c) {
    const double* z = basis_.q(c);
    double w = 0.0;
    for (int l = 0; l < n; ++l) w += z[l] * x_(l);
    for (int l = 0; l < n; ++l) step_(l) -= w * z[l];
  }
}

void PolytopeLeastSquares::rows_gradient(const RowsMatrix& m, const RowsVector& target) {
  const RowsVector error = m * x_ - target;
  gradient_.noalias() = m.transpose() * error;
}

bool PolytopeLeastSquares::run(const RowsMatrix* m, const RowsVector* target) {
  const int rows = constraint_count();
  const double x_scale = 1.0 + x_.cwiseAbs().maxCoeff();
  std::array<double, NullSpaceBasis::kMax> lambda;
  for (int iter = 0; iter < kMaxIterations; ++iter) {
    ++iterations_;
    if (m != nullptr) {
      rows_step(*m, *target);
    } else {
      norm_step();
    }

    const double step_size = step_.cwiseAbs().maxCoeff();
    if (step_size > 1e-13 * x_scale) {
      double alpha = 1.0;
      int blocking = -1;
      for (int j = 0; j < rows; ++j) {
        const auto k = static_cast<std::size_t>(j);
        if (in_working_[k]) continue;
        const double ap = a0_[k] * step_(i0_[k]) + a1_[k] * step_(i1_[k]);
        if (ap <= 1e-12 * step_size * a_norm_[k]) continue;
        const double room = std::max(0.0, sparse_slack(j));
        if (room < alpha * ap) {
          alpha = room / ap;
          blocking = j;
        }
      }
      x_.noalias() += alpha * step_;
      if (blocking >= 0) add_working(blocking);
      continue;
    }

    // Stationary on the working set: keep it if no multiplier says a constraint is holding
    // the objective back.
    if (m != nullptr) {
      const double residual = (*m * x_ - *target).cwiseAbs().maxCoeff();
      if (residual <= 1e-12 * (1.0 + target->cwiseAbs().maxCoeff())) return true;
      rows_gradient(*m, *target);
    } else {
      gradient_ = x_;
    }
    int working = 0;
    for (int k = 0; k < basis_.rank(); ++k) working += basis_.tag(k) >= 0;
    if (working == 0) return true;
    const Vector descent = -gradient_;
    basis_.coefficients(descent.data(), lambda.data());
    const double tolerance = 1e-9 * (gradient_.cwiseAbs().maxCoeff() + 1e-12);
    int drop = -1;
    double most_negative = -tolerance;
    for (int k = 0; k < basis_.rank(); ++k) {
      if (basis_.tag(k) < 0) continue;
      const double mu = lambda[static_cast<std::size_t>(k)];
      if (mu < most_negative) {
        most_negative = mu;
        drop = k;
      }
    }
    if (drop < 0) return true;
    in_working_[static_cast<std::size_t>(basis_.tag(drop))] = 0;
    basis_.remove(drop);
    unpark();
  }
  return false;
}

void PolytopeLeastSquares::hold(const RowsMatrix& m) {
  // Keep the held rows and the working set linearly independent, so the multipliers are
  // unique. A held row already implied by the held ones adds nothing; one implied only with
  // the help of working constraints replaces one of those, which is then implied by the held
  // rows and the rest and so cannot block anything while they stay.
  std::array<double, NullSpaceBasis::kMax> lambda;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    held_.row(held_count_) = m.row(r);
    const double* row = held_.row(held_count_).data();
    const int tag = -1 - held_count_;
    if (basis_.append(row, tag, kRankThreshold)) {
      ++held_count_;
      continue;
    }
    basis_.coefficients(row, lambda.data());
    int replace = -1;
    double largest = 1e-9 * m.row(r).norm();
    for (int k = 0; k < basis_.rank(); ++k) {
      const int j = basis_.tag(k);
      if (j < 0) continue;
      const double share =
          std::abs(lambda[static_cast<std::size_t>(k)]) * a_norm_[static_cast<std::size_t>(j)];
      if (share > largest) {
        largest = share;
        replace = k;
      }
    }
    if (replace < 0) continue;
    const int j = basis_.tag(replace);
    basis_.remove(replace);
    unpark();
    if (basis_.append(row, tag, kRankThreshold)) {
      in_working_[static_cast<std::size_t>(j)] = 0;
      ++held_count_;
    } else {
      add_working(j);
    }
  }
}

}  // namespace omni::allocator
