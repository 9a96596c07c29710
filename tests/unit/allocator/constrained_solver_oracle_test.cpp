// The fast active-set solver against the reference one (reference_least_squares.hpp) on the
// wrenches that make it work hardest: saturating ones, far outside the envelope on every axis,
// and attainable ones that B+ v cannot serve. The final point is unique (the last stage is a
// strictly convex minimum norm), so the two must agree on it, and on every priority axis.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "allocator_test_support.hpp"
#include "omni/allocator/constrained_allocator.hpp"
#include "reference_least_squares.hpp"

namespace omni::allocator {
namespace {

using Reference = ReferenceLeastSquares;

// The allocator's stages, run on the reference solver from a cold interior start.
class ReferenceAllocation {
 public:
  explicit ReferenceAllocation(const ConstrainedAllocator& alloc)
      : alloc_(alloc), solver_(alloc.solver().a(), alloc.solver().b()) {
    const int n = alloc.solver().var_count();
    interior_.setZero(n);
    // Every rotor upright at mid thrust: inside the polygon of both vehicle files.
    for (int i = 0; i + 1 < n; i += 2) interior_(i + 1) = 5.0;
  }

  bool interior_is_feasible() const { return solver_.violation(interior_) < 0.0; }

  Reference::Vector solve(const model::WrenchVector& demand) {
    const auto& b = alloc_.effectiveness();
    const int n = static_cast<int>(b.cols());
    solver_.start(interior_);
    Reference::RowsVector target = demand;
    Reference::RowsMatrix whole = b;
    const bool converged = solver_.minimise(whole, target);
    const double tolerance = 1e-9 * (1.0 + demand.cwiseAbs().maxCoeff());
    if (!converged || (b * solver_.x() - target).cwiseAbs().maxCoeff() > tolerance) {
      solver_.start(solver_.x());
      const int axes[4][2] = {{kTauX, kTauY}, {kFz, 0}, {kTauZ, 0}, {kFx, kFy}};
      const int counts[4] = {2, 1, 1, 2};
      for (int s = 0; s < 4; ++s) {
        Reference::RowsMatrix m(counts[s], n);
        Reference::RowsVector t(counts[s]);
        for (int k = 0; k < counts[s]; ++k) {
          m.row(k) = b.row(axes[s][k]);
          t(k) = demand(axes[s][k]);
        }
        solver_.minimise(m, t);
      }
    }
    const Reference::RowsMatrix identity = Reference::RowsMatrix::Identity(n, n);
    solver_.minimise(identity, Reference::RowsVector::Zero(n));
    return solver_.x();
  }

 private:
  const ConstrainedAllocator& alloc_;
  Reference solver_;
  Reference::Vector interior_;
};

struct Agreement {
  double worst_x = 0.0;
  double worst_axis = 0.0;
};

// Compares the allocator's final solver point and wrench with the reference's.
template <class Draw>
Agreement compare(const model::VehicleSpec& vehicle, int count, Draw draw) {
  const AllocationModel m(vehicle);
  ConstrainedAllocator alloc(m, ConstrainedAllocator::Tilt::kFree);
  ReferenceAllocation reference(alloc);
  EXPECT_TRUE(reference.interior_is_feasible());
  std::mt19937 rng(17);
  Agreement worst;
  int failures = 0;
  for (int n = 0; n < count && failures < 5; ++n) {
    const model::WrenchVector v = draw(rng);
    RotorSetpoints r;
    alloc.allocate(v, r);
    const Reference::Vector expected = reference.solve(v);
    const auto& got = alloc.solver().x();
    const double dx = (got - expected).cwiseAbs().maxCoeff();
    const model::WrenchVector dv = alloc.effectiveness() * got - alloc.effectiveness() * expected;
    worst.worst_x = std::max(worst.worst_x, dx);
    worst.worst_axis = std::max(worst.worst_axis, dv.cwiseAbs().maxCoeff());
    if (dx > 1e-7 || dv.cwiseAbs().maxCoeff() > 1e-7) {
      ++failures;
      ADD_FAILURE() << vehicle.name << " sample " << n << ": x differs by " << dx << ", wrench by "
                    << dv.transpose() << " for demand " << v.transpose();
    }
  }
  return worst;
}

model::WrenchVector saturating(std::mt19937& rng, double torque, double yaw, double lateral) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  model::WrenchVector v;
  v << torque * d(rng), torque * d(rng), yaw * d(rng), lateral * d(rng), lateral * d(rng),
      -40.0 + 60.0 * d(rng);
  return v;
}

// Wrenches with only some axes out of reach, so that the later stages have room to work.
model::WrenchVector mixed(std::mt19937& rng, double mass_kg) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  model::WrenchVector v;
  v << 3.0 * d(rng), 3.0 * d(rng), 1.0 * d(rng), 20.0 * d(rng), 20.0 * d(rng),
      -mass_kg * 9.81 * (1.0 + 0.8 * d(rng));
  return v;
}

// The unoptimised, sanitised build (make test-asan, Debug) runs Eigen and the reference solver
// two orders of magnitude slower: a tenth of the wrenches there still sends the sanitisers
// through every path of both solvers, within the test's timeout. The release run checks all.
#ifdef NDEBUG
constexpr int kShare = 1;
#else
constexpr int kShare = 10;
#endif

void expect_agreement(const model::VehicleSpec& vehicle) {
  const double mass = vehicle.mass_kg;
  const Agreement sat = compare(vehicle, 1500 / kShare,
                                [](std::mt19937& rng) { return saturating(rng, 15.0, 5.0, 80.0); });
  const Agreement yaw = compare(vehicle, 500 / kShare,
                                [](std::mt19937& rng) { return saturating(rng, 2.0, 8.0, 30.0); });
  const Agreement mid =
      compare(vehicle, 1500 / kShare, [mass](std::mt19937& rng) { return mixed(rng, mass); });
  ::testing::Test::RecordProperty(
      "worst_x_difference", std::to_string(std::max({sat.worst_x, yaw.worst_x, mid.worst_x})));
}

TEST(ConstrainedSolverOracle, MatchesTheReferenceOnTheX500) {
  expect_agreement(testing::x500());
}

TEST(ConstrainedSolverOracle, MatchesTheReferenceOnTheHexarotor) {
  expect_agreement(testing::hexa());
}

}  // namespace
}  // namespace omni::allocator
