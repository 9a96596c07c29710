// The constrained allocator: exact limits, strict priorities, a larger envelope.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "allocator_test_support.hpp"
#include "omni/allocator/constrained_allocator.hpp"
#include "omni/allocator/lateral_envelope.hpp"
#include "omni/allocator/pseudo_inverse_allocator.hpp"

namespace omni::allocator {
namespace {

using testing::hover;
using testing::max_abs;
using testing::within_exact_limits;

// A witness of attainability, built without the allocator: per rotor a (T, beta) inside the
// allocator's constraint model (the thrust circle shrunk to its inscribed polygon's inner
// radius, or a polygon vertex, which lies on the exact circle), and v = B u.
class AttainableSampler {
 public:
  AttainableSampler(const AllocationModel& m, double chord_loss, unsigned seed)
      : m_(m), inner_(1.0 - chord_loss), rng_(seed) {}

  RotorSetpoints rotors() {
    RotorSetpoints r;
    r.rotor_count = m_.rotor_count();
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < m_.rotor_count(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const RotorLimits& lim = m_.limits(i);
      const double span = lim.tilt_max_rad - lim.tilt_min_rad;
      if (unit(rng_) < 0.25) {
        // A vertex: the chord ends sit on the circle at multiples of the chord width.
        const int chords =
            static_cast<int>(std::ceil(span / ConstrainedAllocator::kChordSpan - 1e-9));
        const int j = std::uniform_int_distribution<int>(0, chords)(rng_);
        r.tilt_rad[k] = lim.tilt_min_rad + span * j / chords;
        r.thrust_n[k] = lim.thrust_max_n;
        continue;
      }
      const double beta = lim.tilt_min_rad + span * unit(rng_);
      const double t_lo = lim.thrust_min_n / std::cos(beta);
      const double t_hi = lim.thrust_max_n * inner_;
      r.tilt_rad[k] = beta;
      r.thrust_n[k] = t_lo + (t_hi - t_lo) * unit(rng_);
    }
    return r;
  }
  model::WrenchVector wrench() { return m_.wrench(rotors()); }

 private:
  const AllocationModel& m_;
  double inner_;
  std::mt19937 rng_;
};

void expect_attains_sampled_wrenches(const model::VehicleSpec& vehicle, int count) {
  const AllocationModel m(vehicle);
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  AttainableSampler sample(m, alloc.chord_thrust_loss(), 3);
  int misses = 0;
  for (int n = 0; n < count; ++n) {
    const model::WrenchVector v = sample.wrench();
    RotorSetpoints r;
    alloc.allocate(v, r);
    ASSERT_TRUE(within_exact_limits(m, r)) << "sample " << n;
    const double rel = max_abs(m.wrench(r) - v) / max_abs(v);
    if (rel > 1e-6) {
      ++misses;
      ADD_FAILURE() << "sample " << n << " missed by " << rel << " relative: " << v.transpose();
      if (misses > 5) return;
    }
  }
}

TEST(Constrained, AttainsTenThousandAttainableWrenchesOnTheX500) {
  expect_attains_sampled_wrenches(testing::x500(), 10000);
}

TEST(Constrained, AttainsAttainableWrenchesOnTheHexarotor) {
  expect_attains_sampled_wrenches(testing::hexa(), 2000);
}

TEST(Constrained, ChordLossIsTheStatedBound) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  // 80 degrees of tilt range in 16 chords of 5 degrees: 1 - cos(2.5 deg).
  EXPECT_NEAR(alloc.chord_thrust_loss(), 1.0 - std::cos(2.5 * std::numbers::pi / 180), 1e-12);
}

TEST(Constrained, NeverViolatesALimitWhateverTheDemand) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> torque(-30.0, 30.0), force(-300.0, 300.0);
  for (int n = 0; n < 2000; ++n) {
    model::WrenchVector v;
    v << torque(rng), torque(rng), torque(rng), force(rng), force(rng), force(rng);
    RotorSetpoints r;
    alloc.allocate(v, r);
    ASSERT_TRUE(within_exact_limits(m, r)) << v.transpose();
    ASSERT_FALSE(r.met_non_finite) << v.transpose();
  }
  RotorSetpoints r;
  model::WrenchVector nan = model::WrenchVector::Constant(std::nan(""));
  alloc.allocate(nan, r);
  EXPECT_TRUE(within_exact_limits(m, r));
}

// A finite demand whose products overflow (the pipeline's wrench check stops such a wrench long
// before; this is the solver's own last line) leaves the solver with no finite answer: the
// setpoints are then its interior point, within limits, and marked, so that the pipeline holds
// its last good command instead of flying this one.
TEST(Constrained, ASolverWithoutAFiniteAnswerMarksItsSetpoints) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  RotorSetpoints r;
  alloc.allocate(model::WrenchVector::Constant(1.7e308), r);
  EXPECT_TRUE(r.met_non_finite);
  EXPECT_TRUE(within_exact_limits(m, r));
  // The interior point (upright, mid thrust), not the model's last clamp of a NaN (minimum
  // thrust): the solver's own mark, not the clamp's.
  for (int i = 0; i < m.rotor_count(); ++i) {
    const RotorLimits& lim = m.limits(i);
    const auto k = static_cast<std::size_t>(i);
    EXPECT_GT(r.thrust_n[k], lim.thrust_min_n + 0.25 * (lim.thrust_max_n - lim.thrust_min_n)) << i;
    EXPECT_NEAR(r.tilt_rad[k], 0.0, 1e-9) << i;
  }
  // The next ordinary demand is answered, unmarked. (The mark is the caller's to clear, as the
  // pipeline does before each wrench.)
  RotorSetpoints next;
  alloc.allocate(hover(m), next);
  EXPECT_FALSE(next.met_non_finite);
  EXPECT_TRUE(within_exact_limits(m, next));
  EXPECT_LT(max_abs(m.wrench(next) - hover(m)), 1e-6);
}

// Priorities, checked with witnesses: the leading axes of v come from an attainable wrench,
// the trailing ones are pushed far out of reach. Every leading axis must then be met exactly.
void expect_priority_prefix_met(int prefix_stages, unsigned seed) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  AttainableSampler sample(m, alloc.chord_thrust_loss(), seed);
  const int order[6] = {kTauX, kTauY, kFz, kTauZ, kFx, kFy};
  const int prefix_axes[5] = {0, 2, 3, 4, 6};
  const int met = prefix_axes[prefix_stages];
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> far(-1.0, 1.0);
  for (int n = 0; n < 300; ++n) {
    model::WrenchVector v = sample.wrench();
    for (int k = met; k < 6; ++k) {
      const int axis = order[k];
      const double scale = axis <= kTauZ ? 40.0 : 400.0;
      v(axis) = scale * (far(rng) > 0 ? 1.0 : -1.0) * (0.5 + std::abs(far(rng)));
    }
    RotorSetpoints r;
    alloc.allocate(v, r);
    ASSERT_TRUE(within_exact_limits(m, r));
    const model::WrenchVector got = m.wrench(r);
    for (int k = 0; k < met; ++k) {
      const int axis = order[k];
      EXPECT_NEAR(got(axis), v(axis), 1e-6 * (1.0 + std::abs(v(axis))))
          << "axis " << axis << " with " << met << " leading axes attainable, sample " << n;
    }
  }
}

TEST(Constrained, RollAndPitchComeFirst) {
  expect_priority_prefix_met(1, 11);
}
TEST(Constrained, ThenVerticalForce) {
  expect_priority_prefix_met(2, 12);
}
TEST(Constrained, ThenYawTorque) {
  expect_priority_prefix_met(3, 13);
}

TEST(Constrained, UnattainableLateralForceIsApproachedAlongItsDirection) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  model::WrenchVector v = hover(m);
  v(kFx) = 200.0;
  RotorSetpoints r;
  alloc.allocate(v, r);
  const model::WrenchVector got = m.wrench(r);
  EXPECT_NEAR(got(kFz), v(kFz), 1e-6 * std::abs(v(kFz)));
  EXPECT_NEAR(got(kTauX), 0.0, 1e-6);
  EXPECT_NEAR(got(kTauZ), 0.0, 1e-6);
  EXPECT_GT(got(kFx), 10.0);
  EXPECT_NEAR(got(kFy), 0.0, 1e-6);
}

TEST(Constrained, AgreesWithThePseudoInverseWhereThatIsWithinLimits) {
  // So a swap between the two in the unsaturated region does not move the rotors.
  const AllocationModel m(testing::x500());
  ConstrainedAllocator con(m, ConstrainedAllocator::Tilt::kFree);
  PseudoInverseAllocator pinv(m);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int n = 0; n < 300; ++n) {
    model::WrenchVector v = hover(m);
    for (int a = 0; a < 3; ++a) v(a) += 0.2 * d(rng);
    for (int a = 3; a < 6; ++a) v(a) += 2.0 * d(rng);
    RotorSetpoints a, b;
    pinv.allocate(v, a);
    con.allocate(v, b);
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(a.thrust_saturation[i] | a.tilt_saturation[i], 0);
      EXPECT_NEAR(a.thrust_n[i], b.thrust_n[i], 1e-7);
      EXPECT_NEAR(a.tilt_rad[i], b.tilt_rad[i], 1e-7);
    }
  }
}

TEST(Constrained, BeatsThePseudoInverseOnTheDiagonalsByAtLeastHalf) {
  const AllocationModel m(testing::x500());
  ConstrainedAllocator con(m, ConstrainedAllocator::Tilt::kFree);
  PseudoInverseAllocator pinv(m);
  for (double deg : {45.0, 135.0, 225.0, 315.0}) {
    const double d = deg * std::numbers::pi / 180.0;
    const double a_pinv = attainable_lateral_accel_m_s2(pinv, m, d);
    const double a_con = attainable_lateral_accel_m_s2(con, m, d);
    EXPECT_GT(a_pinv, 0.5) << deg;
    EXPECT_GE(a_con, 1.5 * a_pinv) << deg << " deg: constrained " << a_con << ", pinv " << a_pinv;
  }
}

}  // namespace
}  // namespace omni::allocator
