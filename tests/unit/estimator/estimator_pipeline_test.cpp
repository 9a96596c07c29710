// DESIGN.md §5 rule 1: one vehicle_state per imu, carrying its origin.
#include <gtest/gtest.h>

#include "omni/estimator/estimator_pipeline.hpp"

namespace omni {
namespace {

TEST(EstimatorPipeline, AnswersEveryImuCarryingItsOrigin) {
  estimator::EstimatorPipeline est;
  for (std::uint64_t k = 1; k <= 5; ++k) {
    msg::Imu imu;
    imu.hdr = {k * 1000, k * 1000, k, 9};
    const msg::VehicleState s = est.on_imu(imu);
    EXPECT_EQ(s.hdr.origin_ns, imu.hdr.stamp_ns);
    EXPECT_EQ(s.hdr.seq, k);
    EXPECT_EQ(s.status, msg::ESTIMATE_UNINITIALISED);
  }
}

}  // namespace
}  // namespace omni
