#include "reference_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni::allocator {

namespace {
// Sliding along the thrust circle's chords takes one iteration per chord and rotor.
constexpr int kMaxIterations = 250;
// Rank decisions on unit-scale rows (B's entries are metres or 1, constraint normals are unit).
constexpr double kRankThreshold = 1e-10;
}  // namespace

ReferenceLeastSquares::ReferenceLeastSquares(const ConstraintMatrix& a, const ConstraintVector& b)
    : a_(a), b_(b), qr_(a.cols(), kMaxWorking), cod_(kMaxRows, a.cols()) {
  if (a.rows() != b.rows() || a.cols() < 1 || a.cols() > kMaxVars) {
    throw std::invalid_argument("ReferenceLeastSquares: A and b do not match");
  }
  const auto n = a.cols();
  x_.setZero(n);
  held_.resize(kMaxRows, n);
  ct_.resize(n, kMaxWorking);
  q_.resize(n, n);
  qr_.setThreshold(kRankThreshold);
  mz_.resize(kMaxRows, n);
  cod_.setThreshold(kRankThreshold);
}

double ReferenceLeastSquares::violation(const Vector& x) const {
  return (a_ * x - b_).maxCoeff();
}

void ReferenceLeastSquares::start(const Vector& x0) {
  x_ = x0;
  held_count_ = 0;
  iterations_ = 0;
  // Keep the constraints still active at x0: from the last cycle's answer they are usually the
  // working set this cycle ends with, which saves most iterations. A subset of an independent
  // set stays independent once the held rows are gone.
  int kept = 0;
  for (int k = 0; k < working_count_; ++k) {
    const int j = working_[static_cast<std::size_t>(k)];
    if (slack(j) <= 1e-9 * (1.0 + std::abs(b_(j)))) {
      working_[static_cast<std::size_t>(kept++)] = j;
    } else {
      in_working_[static_cast<std::size_t>(j)] = false;
    }
  }
  working_count_ = kept;
}

void ReferenceLeastSquares::build_working_basis() {
  const auto n = a_.cols();
  const int cols = held_count_ + working_count_;
  ct_.resize(n, cols);
  for (int k = 0; k < held_count_; ++k) ct_.col(k) = held_.row(k).transpose();
  for (int k = 0; k < working_count_; ++k) {
    ct_.col(held_count_ + k) = a_.row(working_[static_cast<std::size_t>(k)]).transpose();
  }
  if (cols > 0) {
    qr_.compute(ct_);
    q_ = qr_.householderQ();
  } else {
    q_.setIdentity(n, n);
  }
}

bool ReferenceLeastSquares::minimise(const RowsMatrix& m, const RowsVector& target) {
  const auto n = a_.cols();
  if (m.cols() != n || m.rows() != target.rows() || held_count_ + m.rows() > kMaxRows) {
    throw std::invalid_argument("ReferenceLeastSquares::minimise: bad stage shape");
  }
  const double x_scale = 1.0 + x_.cwiseAbs().maxCoeff();
  bool converged = false;
  for (int iter = 0; iter < kMaxIterations; ++iter) {
    ++iterations_;
    build_working_basis();
    const int cols = held_count_ + working_count_;
    const int rank = cols > 0 ? static_cast<int>(qr_.rank()) : 0;
    const int free = static_cast<int>(n) - rank;

    Vector step = Vector::Zero(n);
    if (free > 0) {
      const auto z = q_.rightCols(free);
      mz_.noalias() = m * z;
      cod_.compute(mz_);
      RowsVector residual = target - m * x_;
      Vector coeffs = cod_.solve(residual);
      step.noalias() = z * coeffs;
    }

    if (step.cwiseAbs().maxCoeff() > 1e-13 * x_scale) {
      double alpha = 1.0;
      int blocking = -1;
      const double step_size = step.cwiseAbs().maxCoeff();
      for (int j = 0; j < a_.rows(); ++j) {
        if (in_working_[static_cast<std::size_t>(j)]) continue;
        const double ap = a_.row(j).dot(step);
        if (ap <= 1e-12 * step_size) continue;
        const double room = std::max(0.0, b_(j) - a_.row(j).dot(x_));
        if (room < alpha * ap) {
          alpha = room / ap;
          blocking = j;
        }
      }
      x_.noalias() += alpha * step;
      if (blocking >= 0 && working_count_ < kMaxVars) {
        working_[static_cast<std::size_t>(working_count_++)] = blocking;
        in_working_[static_cast<std::size_t>(blocking)] = true;
      }
      continue;
    }

    // Stationary on the working set: keep it if no multiplier says a constraint is holding
    // the objective back.
    const double residual = (m * x_ - target).cwiseAbs().maxCoeff();
    if (working_count_ == 0 || residual <= 1e-12 * (1.0 + target.cwiseAbs().maxCoeff())) {
      converged = true;
      break;
    }
    const Vector gradient = m.transpose() * (m * x_ - target);
    const Multipliers lambda = qr_.solve(-gradient);
    const double tolerance = 1e-9 * (gradient.cwiseAbs().maxCoeff() + 1e-12);
    int drop = -1;
    double most_negative = -tolerance;
    for (int k = 0; k < working_count_; ++k) {
      const double mu = lambda(held_count_ + k);
      if (mu < most_negative) {
        most_negative = mu;
        drop = k;
      }
    }
    if (drop < 0) {
      converged = true;
      break;
    }
    in_working_[static_cast<std::size_t>(working_[static_cast<std::size_t>(drop)])] = false;
    working_[static_cast<std::size_t>(drop)] = working_[static_cast<std::size_t>(--working_count_)];
  }
  hold(m);
  return converged;
}

int ReferenceLeastSquares::basis_rank() {
  build_working_basis();
  return held_count_ + working_count_ > 0 ? static_cast<int>(qr_.rank()) : 0;
}

void ReferenceLeastSquares::hold(const RowsMatrix& m) {
  // Keep the held rows and the working set linearly independent, so the multipliers are
  // unique: a held row already implied by the others adds nothing, and a working constraint
  // implied by the held rows cannot be blocking anything any more.
  const int saved_working = working_count_;
  working_count_ = 0;
  for (int r = 0; r < m.rows(); ++r) {
    held_.row(held_count_) = m.row(r);
    const int before = held_count_ > 0 ? basis_rank() : 0;
    ++held_count_;
    if (basis_rank() == before) --held_count_;
  }
  const std::array<int, kMaxVars> candidates = working_;
  for (int k = 0; k < saved_working; ++k) {
    const int j = candidates[static_cast<std::size_t>(k)];
    const int before = basis_rank();
    working_[static_cast<std::size_t>(working_count_++)] = j;
    if (basis_rank() == before) {
      --working_count_;
      in_working_[static_cast<std::size_t>(j)] = false;
    }
  }
}

}  // namespace omni::allocator
