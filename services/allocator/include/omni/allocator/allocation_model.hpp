#ifndef OMNI_ALLOCATOR_ALLOCATION_MODEL_HPP
#define OMNI_ALLOCATOR_ALLOCATION_MODEL_HPP

// What every allocator needs from the vehicle file, in fixed-capacity storage so that no
// allocation happens per wrench: the effectiveness matrix B (lib/model, lateral drag torque
// included, torques about the centre of mass) and each rotor's limits.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "omni/model/vehicle.hpp"
#include "omni/model/wrench.hpp"

namespace omni::allocator {

inline constexpr int kMaxRotors = model::kMaxRotors;
inline constexpr int kMaxInputs = 2 * kMaxRotors;  // u = (lat_1, ver_1, ..., lat_N, ver_N)

using InputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxInputs, 1>;
using Effectiveness = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxInputs>;

// Indices into v = [tau; f] (model/wrench.hpp).
enum WrenchAxis : int { kTauX = 0, kTauY, kTauZ, kFx, kFy, kFz };

struct RotorLimits {
  double thrust_min_n = 0.0;
  double thrust_max_n = 0.0;
  double tilt_min_rad = 0.0;
  double tilt_max_rad = 0.0;
  double k_T_n_per_rad2_s2 = 0.0;
};

// One allocator's answer: per-rotor thrust and tilt within the limits, and which limit each
// rotor is held at (msg::SATURATION_*).
struct RotorSetpoints {
  int rotor_count = 0;
  std::array<double, kMaxRotors> thrust_n{};
  std::array<double, kMaxRotors> tilt_rad{};
  std::array<std::uint8_t, kMaxRotors> thrust_saturation{};
  std::array<std::uint8_t, kMaxRotors> tilt_saturation{};
  // Set by enforce_limits when it met a value that was not finite, and left set: an allocator's
  // own last clamp would otherwise hide its fault from the pipeline.
  bool met_non_finite = false;

  void clear_saturation() {
    thrust_saturation.fill(0);
    tilt_saturation.fill(0);
  }
};

class AllocationModel {
 public:
  explicit AllocationModel(const model::VehicleSpec& vehicle);

  int rotor_count() const { return rotor_count_; }
  int input_count() const { return 2 * rotor_count_; }
  const Effectiveness& effectiveness() const { return b_; }
  const RotorLimits& limits(int rotor) const { return limits_[static_cast<std::size_t>(rotor)]; }
  double mass_kg() const { return mass_kg_; }

  // B u for the rotors' thrust and tilt: exact, because B is (DESIGN §6).
  model::WrenchVector wrench(const RotorSetpoints& rotors) const;
  // u = (T sin beta, T cos beta) per rotor.
  void inputs(const RotorSetpoints& rotors, InputVector& u) const;
  // T, beta from u, not clamped.
  void rotors_from_inputs(const InputVector& u, RotorSetpoints& rotors) const;
  // The last line before a command leaves: clamps thrust and tilt into the limits and turns
  // anything non-finite into idle thrust at zero tilt. Returns false if it met a non-finite
  // (and sets rotors.met_non_finite).
  bool enforce_limits(RotorSetpoints& rotors) const;

 private:
  int rotor_count_;
  double mass_kg_;
  Effectiveness b_;
  std::array<RotorLimits, kMaxRotors> limits_{};
};

}  // namespace omni::allocator

#endif
