#pragma once

// One seeded source of random numbers for one noise process (gyro white noise, mocap dropouts,
// ...). Each process owns its own stream, so switching one effect on or off, or changing how
// often it draws, never shifts another's numbers.
//
// The engine is std::mt19937_64, whose output sequence the standard fixes. The distributions are
// written out here rather than taken from <random>, whose std::normal_distribution and
// std::uniform_real_distribution are implementation-defined: a seed then gives the same numbers
// under libstdc++ and libc++ (up to the last-ulp behaviour of log/sin/cos in libm).
//
// Limits: Box-Muller normals; uniform01 has 53-bit resolution. Not for cryptographic use.

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace omni::hal_sim {

// Mixes a model's seed with a fixed per-process id (splitmix64), so streams that share a seed
// are still unrelated and two models given the same seed do not replay each other's noise.
std::uint64_t derive_stream_seed(std::uint64_t seed, std::uint64_t stream_id);

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t stream_id);

  double uniform01();  // [0, 1)
  double normal();     // N(0, 1)
  Eigen::Vector3d normal3();
  // Uniform over [lo, hi], both included; lo <= hi. Unbiased (rejection sampling).
  std::uint32_t uniform_int(std::uint32_t lo, std::uint32_t hi);

 private:
  std::mt19937_64 engine_;
  // Box-Muller yields normals in pairs; the second waits here for the next call.
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace omni::hal_sim
