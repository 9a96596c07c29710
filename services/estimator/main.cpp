// omni-estimator: fuses imu and a mocap source (the mocap_pose topic, or Motive's NatNet stream
// directly) into vehicle_state and estimator_status.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

#include "omni/bus/topics.hpp"
#include "omni/estimator/estimator_config_file.hpp"
#include "omni/estimator/estimator_pipeline.hpp"
#include "omni/estimator/natnet/datagram_queue.hpp"
#include "omni/estimator/natnet/natnet_client.hpp"
#include "omni/estimator/natnet/natnet_decoder.hpp"
#include "omni/estimator/ros2_pose.hpp"
#include "omni/foreign/ros2_msgs.hpp"
#include "omni/runtime/clock_id.hpp"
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
  explicit BusSink(runtime::ServiceMain& svc)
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

struct NatNetFlags {
  estimator::natnet::ClientConfig client;
  int rigid_body_id = -1;
  std::string rigid_body_name;
  std::string up_axis = "y";
  double yaw_offset_deg = 0.0;
  std::uint64_t clock_hz = 0;
  std::string version = "3.0";
  double transit_ms = 0.0;
};

void add_natnet_flags(CLI::App& app, NatNetFlags& f) {
  app.add_option("--natnet-server", f.client.server_address,
                 "Motive's IPv4 address, for server info and model definitions");
  app.add_option("--natnet-multicast", f.client.multicast_group,
                 "multicast group of the data stream; empty for unicast")
      ->capture_default_str();
  app.add_option("--natnet-interface", f.client.interface_address,
                 "local IPv4 address to receive on")
      ->capture_default_str();
  app.add_option("--natnet-data-port", f.client.data_port)->capture_default_str();
  app.add_option("--natnet-command-port", f.client.command_port)->capture_default_str();
  app.add_option("--natnet-rigid-body-id", f.rigid_body_id, "select the rigid body by id");
  app.add_option("--natnet-rigid-body-name", f.rigid_body_name,
                 "select the rigid body by name (from the model definitions)");
  app.add_option("--natnet-up", f.up_axis, "Motive's up axis: y or z")
      ->check(CLI::IsMember({"y", "z"}))
      ->capture_default_str();
  app.add_option("--natnet-yaw-offset-deg", f.yaw_offset_deg,
                 "turn Motive's ground plane about down by this much")
      ->check(omni::runtime::finite_range(-360.0, 360.0))
      ->capture_default_str();
  app.add_option("--natnet-clock-hz", f.clock_hz,
                 "server clock rate; 0 takes it from the server info")
      ->capture_default_str();
  // Motive says its version only when asked, so a receiver that only listens must be told.
  app.add_option("--natnet-version", f.version,
                 "NatNet version of the stream (3.0 to 4.x) until Motive's server info says; "
                 "listening only to Motive 3.1 or later needs 4.1")
      ->check(CLI::Validator(
          [](const std::string& v) {
            return estimator::natnet::parse_version(v)
                       ? std::string()
                       : std::string("'") + v +
                             "' is not a NatNet version from 3.0 to 4.x (MAJOR.MINOR)";
          },
          "MAJOR.MINOR"))
      ->capture_default_str();
  app.add_option("--natnet-transit-ms", f.transit_ms,
                 "network transit from Motive, subtracted from the arrival time")
      ->check(omni::runtime::finite_range(0.0, 100.0))
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  runtime::ServiceMain svc("estimator", "Fuses IMU and mocap poses into vehicle_state");
  std::string mocap_source = "topic";
  svc.app()
      .add_option("--mocap-source", mocap_source,
                  "topic (mocap_pose), natnet (Motive directly) or ros2 (a ROS 2 PoseStamped)")
      ->check(CLI::IsMember({"topic", "natnet", "ros2"}))
      ->capture_default_str();
  std::string ros2_topic = "/vrpn_mocap/omnirotor/pose";
  double ros2_max_age_ms = 200.0;
  svc.app()
      .add_option("--ros2-topic", ros2_topic,
                  "ROS 2 topic of the geometry_msgs/PoseStamped (ENU/FLU), read as rt/<topic>")
      ->capture_default_str();
  svc.app()
      .add_option("--ros2-max-age-ms", ros2_max_age_ms,
                  "older (or future) ROS stamps are replaced by the arrival time")
      ->check(omni::runtime::finite_range(1.0, 10000.0))
      ->capture_default_str();
  std::string config_file;
  svc.app().add_option("--config", config_file,
                       "estimator settings (YAML, see deploy/estimator.yaml); defaults without");
  NatNetFlags natnet_flags;
  add_natnet_flags(svc.app(), natnet_flags);
  if (auto rc = svc.parse(argc, argv)) return *rc;

  const bool lockstep = svc.node_options().profile == bus::QosProfile::kLockstep;
  const auto pipeline = svc.load([&] {
    estimator::PipelineConfig config = config_file.empty()
                                           ? estimator::PipelineConfig{}
                                           : estimator::load_estimator_config(config_file);
    config.source_id = runtime::fresh_clock_id();
    return std::make_shared<estimator::EstimatorPipeline>(config, lockstep);
  });
  if (!pipeline) return runtime::ServiceMain::kBadConfig;
  // Their poses are stamped on this computer's clock, never on the lockstep HAL's sim time.
  if (mocap_source != "topic" && lockstep) {
    spdlog::error("--mocap-source {} streams in real time; it cannot run in lockstep",
                  mocap_source);
    return runtime::ServiceMain::kBadConfig;
  }
  using Ros2PoseTopic = decltype(bus::ros2_topic<geometry_msgs::msg::dds_::PoseStamped_>(""));
  std::optional<Ros2PoseTopic> ros2_pose_topic;
  if (mocap_source == "ros2") {
    ros2_pose_topic = svc.load(
        [&] { return bus::ros2_topic<geometry_msgs::msg::dds_::PoseStamped_>(ros2_topic); });
    if (!ros2_pose_topic) return runtime::ServiceMain::kBadConfig;
  }
  std::unique_ptr<estimator::natnet::NatNetDecoder> decoder;
  if (mocap_source == "natnet") {
    estimator::natnet::DecoderConfig dc;
    dc.rigid_body_id = natnet_flags.rigid_body_id;
    dc.rigid_body_name = natnet_flags.rigid_body_name;
    dc.conversion.up =
        natnet_flags.up_axis == "z" ? estimator::natnet::UpAxis::kZ : estimator::natnet::UpAxis::kY;
    dc.conversion.yaw_offset_rad = natnet_flags.yaw_offset_deg * std::numbers::pi / 180.0;
    dc.clock_hz = natnet_flags.clock_hz;
    dc.version = *estimator::natnet::parse_version(natnet_flags.version);
    dc.network_transit_ns = static_cast<std::uint64_t>(std::llround(natnet_flags.transit_ms * 1e6));
    if (!svc.load([&] {
          decoder = std::make_unique<estimator::natnet::NatNetDecoder>(dc);
          return true;
        })) {
      return runtime::ServiceMain::kBadConfig;
    }
    // Listening only, nothing asks Motive for its server info: without the clock rate every frame
    // was dropped as unstamped, with the service healthy and "waiting for mocap" for good.
    if (natnet_flags.client.server_address.empty() && natnet_flags.clock_hz == 0) {
      spdlog::error(
          "--natnet-clock-hz: listening only (no --natnet-server), nothing asks Motive for its "
          "clock rate, and no frame can be stamped without it: give the rate, or "
          "--natnet-server");
      return runtime::ServiceMain::kBadConfig;
    }
  }
  if (svc.checking()) return svc.checked();
  estimator::EstimatorPipeline& est = **pipeline;
  BusSink sink(svc);
  svc.node().subscribe(bus::topics::imu, [&](const msg::Imu& imu) {
    const auto t0 = std::chrono::steady_clock::now();
    est.on_imu(imu, sink);
    svc.health().record_latency_ns(static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count()));
  });

  std::unique_ptr<estimator::natnet::DatagramQueue> queue;
  std::unique_ptr<estimator::natnet::NatNetClient> client;
  runtime::RateLimitedLog natnet_log;
  std::uint64_t natnet_dropped = 0;
  runtime::RateLimitedLog ros2_stamp_log;
  std::optional<estimator::Ros2PoseIntake> ros2_intake;
  if (mocap_source == "topic") {
    svc.node().subscribe(bus::topics::mocap_pose,
                         [&](const msg::MocapPose& pose) { est.on_mocap(pose, sink); });
  } else if (mocap_source == "ros2") {
    const auto& topic = ros2_pose_topic;
    const auto max_age_ns = static_cast<std::uint64_t>(std::llround(ros2_max_age_ms * 1e6));
    ros2_intake.emplace(max_age_ns);
    svc.node().subscribe(*topic, [&](const geometry_msgs::msg::dds_::PoseStamped_& m) {
      const auto& p = m.pose.position;
      const auto& q = m.pose.orientation;
      bool used_arrival = false;
      const msg::MocapPose pose =
          ros2_intake->pose(Eigen::Vector3d(p.x, p.y, p.z), Eigen::Quaterniond(q.w, q.x, q.y, q.z),
                            m.header.stamp.sec, m.header.stamp.nanosec,
                            estimator::ArrivalClocks::now(), est.clock_id(), &used_arrival);
      // Still a pose, so not rejected; but a driver whose clock is off by more than the max age
      // (not synced to this machine's) costs the filter its latency correction, and is told.
      if (used_arrival) {
        ros2_stamp_log.warn(
            "ros2 pose stamp {}.{:09} s is not within {} ms before now on "
            "CLOCK_REALTIME: its arrival time is taken",
            m.header.stamp.sec, m.header.stamp.nanosec, ros2_max_age_ms);
      }
      est.on_local_pose(pose, sink);
    });
  } else {
    queue = std::make_unique<estimator::natnet::DatagramQueue>();
    const std::optional<bool> ok = svc.load([&] {
      const auto source = svc.node().executor().add_source([&] {
        queue->drain([&](std::span<const std::uint8_t> d, std::uint64_t arrival_ns) {
          const char* why = nullptr;
          const std::uint64_t malformed = decoder->counters().malformed;
          const auto pose = decoder->handle(d, arrival_ns, est.clock_id(), &why);
          // A datagram that does not decode is bad input; a frame without the selected body, or
          // before the clock rate is known, is not, and is only logged.
          if (decoder->counters().malformed != malformed) svc.health().count_rejected();
          if (pose) {
            est.on_local_pose(*pose, sink);
          } else if (why != nullptr) {
            natnet_log.warn("natnet: {}", why);
          }
          client->set_satisfied(decoder->satisfied());
        });
        if (const std::uint64_t dropped = queue->dropped(); dropped != natnet_dropped) {
          natnet_log.warn(
              "natnet: {} datagrams dropped in all: the estimator fell behind the "
              "stream (the newest are kept)",
              dropped);
          natnet_dropped = dropped;
        }
      });
      client = std::make_unique<estimator::natnet::NatNetClient>(
          natnet_flags.client,
          [&, source](std::span<const std::uint8_t> d, std::uint64_t arrival_ns) {
            queue->push(d, arrival_ns);
            svc.node().executor().notify(source);
          });
      return true;
    });
    if (!ok) return runtime::ServiceMain::kBadConfig;
    client->start();
  }
  svc.health().set_state(msg::SERVICE_OK, status_name(msg::ESTIMATE_UNINITIALISED));
  spdlog::info("estimator: mocap from {}, {} pairing",
               mocap_source == "topic"  ? "topic mocap_pose"
               : mocap_source == "ros2" ? "ROS 2 PoseStamped rt" + ros2_topic
                                        : std::string("NatNet"),
               lockstep ? "lockstep" : "real-time");
  const int rc = svc.spin();
  if (client) client->stop();
  return rc;
}
