#ifndef OMNI_ALLOCATOR_CONSTRAINED_ALLOCATOR_HPP
#define OMNI_ALLOCATOR_CONSTRAINED_ALLOCATOR_HPP

// Constrained allocation with strict priorities, as lexicographic least squares on the rotor
// forces u = (lat_i, ver_i) (polytope_least_squares.hpp for the solver and why it was chosen).
//
// Constraint model, per rotor, all linear in (lat, ver):
//   ver >= T_min                         convex, and implies T >= T_min (DESIGN §6)
//   beta_min <= atan2(lat, ver) <= beta_max, which for ver > 0 is the exact cone
//                                        lat cos(beta_max) - ver sin(beta_max) <= 0 and its twin
//   T <= T_max, the circle's arc over the tilt range replaced by K inscribed chords of at most
//               kChordSpan; inscribed, so every answer also satisfies the exact circle, and at
//               worst gives up T_max (1 - cos(kChordSpan / 2)) = 0.095 % of T_max mid-chord.
//
// Order (PX4's desaturation order, extended to thrust-x/y):
//   0. the minimum-norm exact solution B+ v: if it is within the limits it is the answer (for
//      `conventional`, exact on the axes the rotors can move at all: thrust and torques);
//   else, from a fixed interior point, lexicographically
//   1. roll and pitch torque, 2. vertical force, 3. yaw torque, 4. lateral force;
//   then, with everything above held, the minimum-norm u. An attainable wrench needs no stage
//   of its own: each stage then meets its axes exactly, so the stages end on the same set
//   {B u = v} within the limits, and the minimum norm on it is the same unique answer. Among exact
//   solutions that is the pseudo-inverse's own answer whenever the pseudo-inverse is within the
//   limits, so swapping between the two in the unsaturated region does not move the rotors.
//
// The tilt-locked variant (`conventional`) has only the ver_i as unknowns, with
// T_min <= ver_i <= T_max: a quad mixer from the same geometry, desaturated in the same order.
//
// Limits: the chords cost up to 0.095 % of T_max; the solver stops at its iteration cap on a
// feasible but suboptimal point (never seen in the tests); servo rate is left to the HAL.

#include <array>
#include <memory>
#include <string>

#include "omni/allocator/allocator.hpp"
#include "omni/allocator/polytope_least_squares.hpp"

namespace omni::allocator {

class ConstrainedAllocator final : public Allocator {
 public:
  enum class Tilt { kFree, kLocked };
  static constexpr double kChordSpan = 5.0 * 3.14159265358979323846 / 180.0;

  ConstrainedAllocator(const AllocationModel& model, Tilt tilt);

  std::string_view name() const override { return name_; }
  const char* refuses_mode(std::uint8_t control_mode) const override;
  void allocate(const model::WrenchVector& demand, RotorSetpoints& out) override;
  // Nothing carries over from one wrench to the next (allocate() says why).
  void reset() override {}

  // The polytope the allocator works in, over its own unknowns (u, or the ver_i when locked).
  const PolytopeLeastSquares& solver() const { return *solver_; }
  // Maps the allocator's unknowns to u = (lat_i, ver_i).
  void inputs_from_unknowns(const PolytopeLeastSquares::Vector& x, InputVector& u) const;
  // Its unknowns' effectiveness: B, or B's vertical columns when locked.
  const PolytopeLeastSquares::RowsMatrix& effectiveness() const { return b_; }
  // Worst-case inner approximation of the thrust circle, as a fraction of T_max.
  double chord_thrust_loss() const;

 private:
  enum class Limit : std::uint8_t { kThrustLower, kThrustUpper, kTiltLower, kTiltUpper };
  struct Row {
    int rotor;
    Limit limit;
  };

  // Flags and rotor values from the solver's point.
  void finish(RotorSetpoints& out);

  const AllocationModel& model_;
  Tilt tilt_;
  std::string name_;
  int unknowns_;
  std::array<Row, PolytopeLeastSquares::kMaxConstraints> rows_{};
  std::unique_ptr<PolytopeLeastSquares> solver_;
  PolytopeLeastSquares::RowsMatrix b_;
  Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxInputs, 6> pinv_;
  PolytopeLeastSquares::Vector candidate_;
  // 1 for the wrench axes some unknown moves, 0 for those none does.
  model::WrenchVector reachable_axes_ = model::WrenchVector::Zero();
  std::array<PolytopeLeastSquares::RowsMatrix, 4> priority_stages_;
  std::array<std::array<int, 2>, 4> priority_axes_{};
  std::array<int, 4> priority_axis_count_{};
  PolytopeLeastSquares::Vector interior_;
  InputVector u_;
};

}  // namespace omni::allocator

#endif
