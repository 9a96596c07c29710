#include "omni/hal_sim/disturbance_field.hpp"

#include <cmath>

namespace omni::hal_sim {
namespace {
constexpr std::uint64_t kGustStream = 0x6775737400000001ULL;  // "gust"
}

DisturbanceField::DisturbanceField(const Scenario& scenario, std::uint64_t seed)
    : wind_force_ned_n_(scenario.wind_force_ned_n),
      gusts_(scenario.gusts),
      pulses_(scenario.pulses),
      gust_noise_(seed, kGustStream) {}

const model::Disturbance& DisturbanceField::step(double t_s, double dt_s) {
  if (gusts_.sigma_n > 0.0) {
    const double a = std::exp(-dt_s / gusts_.time_constant_s);
    gust_ned_n_ = a * gust_ned_n_ + gusts_.sigma_n * std::sqrt(1.0 - a * a) * gust_noise_.normal3();
  }
  current_.force_ned_n = wind_force_ned_n_ + gust_ned_n_;
  current_.torque_frd_nm.setZero();
  // A pulse acts on the steps whose start lies inside its window.
  for (const DisturbancePulse& p : pulses_) {
    if (t_s >= p.t_s && t_s < p.t_s + p.duration_s) {
      current_.force_ned_n += p.force_ned_n;
      current_.torque_frd_nm += p.torque_frd_nm;
    }
  }
  return current_;
}

}  // namespace omni::hal_sim
