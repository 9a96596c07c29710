#include "omni/allocator/null_space_basis.hpp"

#include <cmath>

namespace omni::allocator {

void NullSpaceBasis::reset(int n) {
  n_ = n;
  r_ = 0;
  q_.fill(0.0);
  for (int i = 0; i < n; ++i) qe(i, i) = 1.0;
}

bool NullSpaceBasis::append(const double* a, int tag, double tolerance) {
  std::array<double, kMax> w;
  double norm2 = 0.0;
  for (int i = 0; i < n_; ++i) norm2 += a[i] * a[i];
  for (int j = 0; j < n_; ++j) {
    const double* col = q(j);
    double s = 0.0;
    for (int i = 0; i < n_; ++i) s += col[i] * a[i];
    w[static_cast<std::size_t>(j)] = s;
  }
  return append_projected(w, std::sqrt(norm2), tag, tolerance);
}

bool NullSpaceBasis::append_sparse(int i0, double a0, int i1, double a1, int tag,
                                   double tolerance) {
  std::array<double, kMax> w;
  for (int j = 0; j < n_; ++j) {
    const double* col = q(j);
    w[static_cast<std::size_t>(j)] = a0 * col[i0] + a1 * col[i1];
  }
  return append_projected(w, std::sqrt(a0 * a0 + a1 * a1), tag, tolerance);
}

bool NullSpaceBasis::append_projected(std::array<double, kMax>& w, double norm, int tag,
                                      double tolerance) {
  if (r_ >= n_) return false;
  double tail2 = 0.0;
  for (int j = r_; j < n_; ++j)
    tail2 += w[static_cast<std::size_t>(j)] * w[static_cast<std::size_t>(j)];
  const double sigma = std::sqrt(tail2);
  if (!(sigma > tolerance * norm)) return false;
  const double lead = w[static_cast<std::size_t>(r_)];
  double diagonal = lead;
  if (r_ + 1 < n_) {
    // Reflect Q's trailing columns so the new normal has one component outside the span.
    diagonal = lead >= 0.0 ? -sigma : sigma;
    w[static_cast<std::size_t>(r_)] = lead - diagonal;
    const double scale = 1.0 / (sigma * (sigma + std::abs(lead)));
    for (int i = 0; i < n_; ++i) {
      double s = 0.0;
      for (int j = r_; j < n_; ++j) s += qe(i, j) * w[static_cast<std::size_t>(j)];
      s *= scale;
      for (int j = r_; j < n_; ++j) qe(i, j) -= s * w[static_cast<std::size_t>(j)];
    }
  }
  for (int i = 0; i < r_; ++i) re(i, r_) = w[static_cast<std::size_t>(i)];
  re(r_, r_) = diagonal;
  tags_[static_cast<std::size_t>(r_)] = tag;
  ++r_;
  return true;
}

void NullSpaceBasis::remove(int k) {
  for (int c = k; c + 1 < r_; ++c) {
    for (int i = 0; i <= c + 1; ++i) re(i, c) = re(i, c + 1);
    tags_[static_cast<std::size_t>(c)] = tags_[static_cast<std::size_t>(c + 1)];
  }
  --r_;
  // R is now upper Hessenberg from column k on: rotate rows (i, i+1) back to triangular, and Q's
  // columns with them so that Q R is unchanged.
  for (int i = k; i < r_; ++i) {
    const double a = re(i, i);
    const double b = re(i + 1, i);
    // Entries are unit-scale (normals and B rows), so no over- or underflow guard is needed.
    const double h = std::sqrt(a * a + b * b);
    if (h == 0.0) continue;
    const double c = a / h;
    const double s = b / h;
    for (int j = i; j < r_; ++j) {
      const double top = re(i, j);
      const double bottom = re(i + 1, j);
      re(i, j) = c * top + s * bottom;
      re(i + 1, j) = -s * top + c * bottom;
    }
    re(i + 1, i) = 0.0;
    for (int row = 0; row < n_; ++row) {
      const double left = qe(row, i);
      const double right = qe(row, i + 1);
      qe(row, i) = c * left + s * right;
      qe(row, i + 1) = -s * left + c * right;
    }
  }
}

void NullSpaceBasis::coefficients(const double* v, double* lambda) const {
  for (int j = 0; j < r_; ++j) {
    const double* col = q(j);
    double s = 0.0;
    for (int i = 0; i < n_; ++i) s += col[i] * v[i];
    lambda[j] = s;
  }
  for (int j = r_ - 1; j >= 0; --j) {
    double s = lambda[j];
    for (int l = j + 1; l < r_; ++l) s -= re(j, l) * lambda[l];
    lambda[j] = s / re(j, j);
  }
}

}  // namespace omni::allocator
