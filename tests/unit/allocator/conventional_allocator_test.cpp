// `conventional`: tilts locked at 0, a quad mixer from the same geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "allocator_test_support.hpp"
#include "omni/allocator/constrained_allocator.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::allocator {
namespace {

using testing::hover;

// The textbook quad-X mixer, written from the X500's geometry alone: rotors at (+-d, +-d),
// thrust up, yaw from drag. Its four columns are orthogonal, so the inverse is closed-form:
//   T_i = -f_z/4 - tau_x y_i/(4 d^2) + tau_y x_i/(4 d^2) + tau_z s_i/(4 k_Q/k_T).
double quad_x_mixer(const model::VehicleSpec& v, int i, const model::WrenchVector& w) {
  const model::RotorSpec& r = v.rotors[static_cast<std::size_t>(i)];
  const double d2 = r.position_frd_m.x() * r.position_frd_m.x();
  return -w(kFz) / 4 - w(kTauX) * r.position_frd_m.y() / (4 * d2) +
         w(kTauY) * r.position_frd_m.x() / (4 * d2) + w(kTauZ) * r.spin / (4 * r.k_Q_over_k_T_m);
}

TEST(Conventional, MatchesTheQuadXMixerWithTiltsAtZero) {
  const model::VehicleSpec vehicle = testing::x500();
  const AllocationModel m(vehicle);
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kLocked);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int n = 0; n < 500; ++n) {
    model::WrenchVector v = hover(m);
    v(kTauX) += 0.8 * d(rng);
    v(kTauY) += 0.8 * d(rng);
    v(kTauZ) += 0.05 * d(rng);
    v(kFz) += 4.0 * d(rng);
    RotorSetpoints r;
    alloc.allocate(v, r);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(r.tilt_rad[i], 0.0);
      EXPECT_NEAR(r.thrust_n[i], quad_x_mixer(vehicle, i, v), 1e-9) << "rotor " << i;
    }
  }
}

// A lateral force it cannot make must not push conventional onto the solver: B+ v of the
// tilt-locked B is returned directly, and it is what the full lexicographic solve gives.
TEST(Conventional, DirectPathWithLateralForceMatchesTheSolver) {
  const model::VehicleSpec vehicle = testing::x500();
  const AllocationModel m(vehicle);
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kLocked);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int n = 0; n < 300; ++n) {
    model::WrenchVector v = hover(m);
    v(kTauX) += 0.8 * d(rng);
    v(kTauY) += 0.8 * d(rng);
    v(kTauZ) += 0.05 * d(rng);
    v(kFz) += 4.0 * d(rng);
    v(kFx) = 5.0 * d(rng);
    v(kFy) = 5.0 * d(rng);
    RotorSetpoints r;
    alloc.allocate(v, r);
    EXPECT_EQ(alloc.solver().iterations(), 0) << "sample " << n << " took the solver";
    // The solver's answer for the same wrench without the unreachable axes.
    model::WrenchVector reachable = v;
    reachable(kFx) = 0.0;
    reachable(kFy) = 0.0;
    RotorSetpoints expected;
    ConstrainedAllocator(m, ConstrainedAllocator::Tilt::kLocked).allocate(reachable, expected);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(r.tilt_rad[i], 0.0);
      EXPECT_NEAR(r.thrust_n[i], expected.thrust_n[i], 1e-9) << "rotor " << i;
      EXPECT_NEAR(r.thrust_n[i], quad_x_mixer(vehicle, i, v), 1e-9) << "rotor " << i;
    }
  }
}

TEST(Conventional, KeepsTiltsAtZeroAndThrustInRangeWhenSaturated) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kLocked);
  model::WrenchVector v = hover(m);
  v(kTauX) = 20.0;  // far beyond the ~4.6 N m of roll authority
  v(kFx) = 5.0;     // cannot be produced at all
  RotorSetpoints r;
  alloc.allocate(v, r);
  EXPECT_TRUE(testing::within_exact_limits(m, r));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.tilt_rad[i], 0.0);
  // Roll first: the achieved roll torque is the most the rotors can give.
  const model::WrenchVector got = m.wrench(r);
  EXPECT_GT(got(kTauX), 4.0);
}

TEST(Conventional, RefusesOmniModeWithTheReason) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kLocked);
  const char* why = alloc.refuses_mode(msg::CONTROL_MODE_OMNI);
  ASSERT_NE(why, nullptr);
  EXPECT_NE(std::string(why).find("lateral force"), std::string::npos);
  EXPECT_EQ(alloc.refuses_mode(msg::CONTROL_MODE_CONVENTIONAL), nullptr);
}

}  // namespace
}  // namespace omni::allocator
