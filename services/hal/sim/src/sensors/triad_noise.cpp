#include "omni/hal_sim/sensors/triad_noise.hpp"

#include <cmath>
#include <utility>

namespace omni::hal_sim {

TriadNoise::TriadNoise(double white_sigma, double walk_density, const Eigen::Vector3d& initial_bias,
                       RandomStream white_stream, RandomStream walk_stream)
    : white_sigma_(white_sigma),
      walk_density_(walk_density),
      bias_(initial_bias),
      white_stream_(std::move(white_stream)),
      walk_stream_(std::move(walk_stream)) {}

void TriadNoise::walk(double dt_s) {
  // A switched-off process draws nothing; its stream is its own, so no other sequence shifts.
  if (walk_density_ == 0.0 || dt_s <= 0.0) return;
  bias_ += walk_density_ * std::sqrt(dt_s) * walk_stream_.normal3();
}

Eigen::Vector3d TriadNoise::measure(const Eigen::Vector3d& truth) {
  if (white_sigma_ == 0.0) return truth + bias_;
  return truth + bias_ + white_sigma_ * white_stream_.normal3();
}

}  // namespace omni::hal_sim
