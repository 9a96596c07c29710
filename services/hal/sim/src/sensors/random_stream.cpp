#include "omni/hal_sim/sensors/random_stream.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace omni::hal_sim {

namespace {

// splitmix64's finaliser: a bijection that spreads nearby inputs (seed 1, 2, ...) far apart.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t derive_stream_seed(std::uint64_t seed, std::uint64_t stream_id) {
  return mix64(seed + 0x9e3779b97f4a7c15ULL * (stream_id + 1));
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream_id)
    : engine_(derive_stream_seed(seed, stream_id)) {}

double RandomStream::uniform01() {
  // The top 53 bits fill a double's mantissa exactly.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double RandomStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  // 1 - u lies in (0, 1], so the log is finite.
  const double radius = std::sqrt(-2.0 * std::log(1.0 - uniform01()));
  const double angle = 2.0 * std::numbers::pi * uniform01();
  spare_normal_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::Vector3d RandomStream::normal3() {
  // Separate statements: the order of draws must not depend on the compiler.
  const double x = normal();
  const double y = normal();
  const double z = normal();
  return {x, y, z};
}

std::uint32_t RandomStream::uniform_int(std::uint32_t lo, std::uint32_t hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(hi) - lo + 1;
  // Reject the top partial block of the 64-bit range so every value is equally likely.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % span;
  std::uint64_t draw = engine_();
  while (draw >= limit) draw = engine_();
  return lo + static_cast<std::uint32_t>(draw % span);
}

}  // namespace omni::hal_sim
