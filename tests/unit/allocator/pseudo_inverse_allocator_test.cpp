// The paper's allocator: u = B+ v, T = |(lat, ver)|, beta = atan2(lat, ver), Omega = sqrt(T/k_T).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "allocator_test_support.hpp"
#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/allocator/pseudo_inverse_allocator.hpp"
#include "omni/model/rotor_wrench_map.hpp"

namespace omni::allocator {
namespace {

using testing::hover;
using testing::max_abs;

// Small wrenches around hover stay inside every limit, so nothing may clip.
model::WrenchVector near_hover(const AllocationModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> torque(-0.3, 0.3), force(-3.0, 3.0);
  model::WrenchVector v = hover(m);
  for (int a = 0; a < 3; ++a) v(a) += torque(rng);
  for (int a = 3; a < 6; ++a) v(a) += force(rng);
  return v;
}

TEST(PseudoInverse, ReproducesUnsaturatedWrenchesExactly) {
  const AllocationModel m(testing::x500());
  PseudoInverseAllocator alloc(m);
  std::mt19937 rng(1);
  for (int n = 0; n < 1000; ++n) {
    const model::WrenchVector v = near_hover(m, rng);
    RotorSetpoints r;
    alloc.allocate(v, r);
    for (int i = 0; i < m.rotor_count(); ++i) {
      ASSERT_EQ(r.thrust_saturation[i], 0) << "rotor " << i << " clipped for " << v.transpose();
      ASSERT_EQ(r.tilt_saturation[i], 0);
    }
    EXPECT_LT(max_abs(m.wrench(r) - v), 1e-9) << v.transpose();
  }
}

TEST(PseudoInverse, IsTheMinimumNormSolution) {
  // B+ v is the u of least norm with B u = v: any null-space direction added makes it longer.
  const AllocationModel m(testing::x500());
  PseudoInverseAllocator alloc(m);
  InputVector u;
  alloc.unclipped_inputs(hover(m), u);
  const Eigen::MatrixXd b = m.effectiveness();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(b);
  const Eigen::MatrixXd null = lu.kernel();
  ASSERT_EQ(null.cols(), 2);
  for (int c = 0; c < null.cols(); ++c) EXPECT_NEAR(u.dot(null.col(c)), 0.0, 1e-12);
  // At hover the minimum-norm split is even and untilted (DESIGN §6).
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(u(2 * i), 0.0, 1e-12);
    EXPECT_NEAR(u(2 * i + 1), m.mass_kg() * model::kStandardGravity_m_s2 / 4, 1e-12);
  }
}

TEST(PseudoInverse, RecoveryRoundTripsThroughTheModelsForwardMap) {
  // T, beta and Omega as the pipeline publishes them, pushed through lib/model's exact rotor
  // wrench map (not B), give back the demanded wrench; and k_T Omega^2 gives back T.
  const model::VehicleSpec vehicle = testing::x500();
  AllocatorPipeline pipeline(vehicle, {.allocator = "pseudo_inverse"});
  const model::RotorWrenchMap map(vehicle);
  std::mt19937 rng(2);
  for (int n = 0; n < 200; ++n) {
    const model::WrenchVector v = near_hover(pipeline.model(), rng);
    const auto& out = pipeline.on_wrench(testing::wrench_msg(v, static_cast<std::uint64_t>(n + 1)));
    ASSERT_TRUE(out.command.armed);
    Eigen::VectorXd thrust(4), tilt(4);
    for (int i = 0; i < 4; ++i) {
      thrust(i) = out.command.thrust_n[i];
      tilt(i) = out.command.tilt_rad[i];
      const double k_t = vehicle.rotors[static_cast<std::size_t>(i)].k_T_n_per_rad2_s2;
      EXPECT_NEAR(k_t * out.command.speed_rad_s[i] * out.command.speed_rad_s[i], thrust(i), 1e-9);
    }
    const model::WrenchVector back = map.wrench(thrust, tilt).as_vector();
    EXPECT_LT(max_abs(back - v), 1e-9) << v.transpose();
  }
}

TEST(PseudoInverse, ClipsToTheLimitsAndSaysSo) {
  const AllocationModel m(testing::x500());
  PseudoInverseAllocator alloc(m);
  model::WrenchVector v = hover(m);
  v(kFx) = 40.0;  // far past what untilted-even-spread geometry allows
  RotorSetpoints r;
  alloc.allocate(v, r);
  EXPECT_TRUE(testing::within_exact_limits(m, r));
  int flagged = 0;
  for (int i = 0; i < 4; ++i) flagged += r.tilt_saturation[i] != 0;
  EXPECT_GT(flagged, 0);
  EXPECT_GT(max_abs(m.wrench(r) - v), 1.0);
}

// A rotor cannot push down. Asked to (a roll torque past what the collective leaves to the rotors
// on one side), it gives its least thrust. Kept at the demand's length with its tilt clipped from
// near 180 degrees to the gimbal's limit, it pushed up instead, lifting where nothing was asked.
TEST(PseudoInverse, ARotorAskedToPushDownGivesItsLeastThrustNotAnUpwardOne) {
  const AllocationModel m(testing::x500());
  PseudoInverseAllocator alloc(m);
  model::WrenchVector v = hover(m);
  v(kTauX) = 8.0;
  RotorSetpoints r;
  alloc.allocate(v, r);
  EXPECT_TRUE(testing::within_exact_limits(m, r));
  int least = 0;
  for (int i = 0; i < m.rotor_count(); ++i) {
    if (r.thrust_saturation[i] != msg::SATURATION_LOWER) continue;
    ++least;
    EXPECT_DOUBLE_EQ(r.thrust_n[i], m.limits(i).thrust_min_n) << "rotor " << i;
    EXPECT_EQ(r.tilt_rad[i], 0.0) << "upright, not at a limit whose side the noise picks";
    EXPECT_EQ(r.tilt_saturation[i], 0) << "and not reported at one";
  }
  EXPECT_EQ(least, 2) << "the two rotors on the side the torque pushes down";
}

}  // namespace
}  // namespace omni::allocator
