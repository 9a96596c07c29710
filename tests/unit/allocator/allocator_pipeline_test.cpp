// DESIGN.md §5 rule 1: one actuator_command and one allocator_status per wrench.
#include <gtest/gtest.h>

#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/model/vehicle.hpp"

namespace omni {
namespace {

model::VehicleSpec x500() {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                  "/deploy/vehicles/x500-gimbal.yaml");
}

TEST(AllocatorPipeline, AnswersEveryWrenchCarryingItsOrigin) {
  allocator::AllocatorPipeline alloc(x500());
  for (std::uint64_t k = 1; k <= 5; ++k) {
    msg::WrenchSetpoint w;
    w.hdr = {k * 1000, k * 1000, k, 9};
    const auto& out = alloc.on_wrench(w);
    EXPECT_EQ(out.command.hdr.origin_ns, w.hdr.origin_ns);
    EXPECT_EQ(out.status.hdr.origin_ns, w.hdr.origin_ns);
    EXPECT_EQ(out.command.hdr.clock_id, 9u);
    EXPECT_FALSE(out.command.armed);
    EXPECT_EQ(out.command.rotor_count, 4);
    for (double t : out.command.thrust_n) EXPECT_EQ(t, 0.0);
  }
}

}  // namespace
}  // namespace omni
