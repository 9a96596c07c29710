#pragma once

// Running mean and variance (Welford) and the tolerances the statistical tests accept, sized so
// a correct model essentially never fails with the fixed seeds (5 standard errors).

#include <cmath>
#include <cstddef>

namespace omni::hal_sim::test {

class SampleStats {
 public:
  void add(double x) {
    ++n_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta * (x - mean_);
  }
  std::size_t count() const { return n_; }
  double mean() const { return mean_; }
  double variance() const { return n_ > 1 ? m2_ / static_cast<double>(n_ - 1) : 0.0; }
  double stddev() const { return std::sqrt(variance()); }

 private:
  std::size_t n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

inline constexpr double kSigmas = 5.0;

// Standard error of a normal sample's mean, its standard deviation and its variance.
inline double mean_tolerance(double sigma, std::size_t n) {
  return kSigmas * sigma / std::sqrt(static_cast<double>(n));
}
inline double stddev_tolerance(double sigma, std::size_t n) {
  return kSigmas * sigma / std::sqrt(2.0 * static_cast<double>(n));
}
inline double variance_tolerance(double variance, std::size_t n) {
  return kSigmas * variance * std::sqrt(2.0 / static_cast<double>(n - 1));
}
// Of a fraction estimated from n independent trials.
inline double fraction_tolerance(double p, std::size_t n) {
  return kSigmas * std::sqrt(p * (1.0 - p) / static_cast<double>(n));
}

}  // namespace omni::hal_sim::test
