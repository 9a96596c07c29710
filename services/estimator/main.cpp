// omni-estimator: fuses imu and mocap_pose into vehicle_state and estimator_status.
#include <spdlog/spdlog.h>

#include <chrono>

#include "omni/bus/topics.hpp"
#include "omni/estimator/estimator_pipeline.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/service_main.hpp"

namespace {

using namespace omni;

const char* status_name(std::uint8_t s) {
  switch (s) {
    case msg::ESTIMATE_OK:
      return "estimate OK";
    case msg::ESTIMATE_DEGRADED:
      return "estimate DEGRADED: mocap late";
    case msg::ESTIMATE_LOST:
      return "estimate LOST: no mocap";
    default:
      return "estimate UNINITIALISED: waiting for mocap";
  }
}

// Writes the pipeline's outputs to the bus and keeps health in step with the estimate.
class BusSink : public estimator::PipelineSink {
 public:
  BusSink(runtime::ServiceMain& svc)
      : svc_(svc),
        state_pub_(svc.node().publish(bus::topics::vehicle_state)),
        status_pub_(svc.node().publish(bus::topics::estimator_status)) {}

  void state(const msg::VehicleState& s) override {
    state_pub_.write(s);
    svc_.health().count_loop();
    if (s.status != last_status_) {
      last_status_ = s.status;
      svc_.health().set_state(msg::SERVICE_OK, status_name(s.status));
    }
  }
  void status(const msg::EstimatorStatus& s) override { status_pub_.write(s); }
  void rejected(const char* what, const char* reason) override {
    svc_.health().count_rejected();
    log_.warn("rejected {}: {}", what, reason);
  }

 private:
  runtime::ServiceMain& svc_;
  bus::Publisher<msg::VehicleState> state_pub_;
  bus::Publisher<msg::EstimatorStatus> status_pub_;
  runtime::RateLimitedLog log_;
  std::uint8_t last_status_ = 255;
};

}  // namespace

int main(int argc, char** argv) {
  runtime::ServiceMain svc("estimator", "Fuses IMU and mocap poses into vehicle_state");
  if (auto rc = svc.parse(argc, argv)) return *rc;

  const bool lockstep = svc.node().options().profile == bus::QosProfile::kLockstep;
  const auto pipeline = svc.load([&] {
    return std::make_unique<estimator::EstimatorPipeline>(estimator::PipelineConfig{}, lockstep);
  });
  if (!pipeline) return runtime::ServiceMain::kBadConfig;
  estimator::EstimatorPipeline& est = **pipeline;
  BusSink sink(svc);
  svc.node().subscribe(bus::topics::imu, [&](const msg::Imu& imu) {
    const auto t0 = std::chrono::steady_clock::now();
    est.on_imu(imu, sink);
    svc.health().record_latency_ns(static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count()));
  });
  svc.node().subscribe(bus::topics::mocap_pose,
                       [&](const msg::MocapPose& pose) { est.on_mocap(pose, sink); });
  svc.health().set_state(msg::SERVICE_OK, status_name(msg::ESTIMATE_UNINITIALISED));
  spdlog::info("estimator: mocap from topic mocap_pose, {} pairing",
               lockstep ? "lockstep" : "real-time");
  return svc.spin();
}
