// Cost of the estimator's two hot paths, for issue 4's goals: <= 5 us per IMU propagation and
// <= 50 us per mocap update with 10 ms of re-propagation included.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "omni/estimator/error_state_ekf.hpp"
#include "omni/estimator/estimator_pipeline.hpp"
#include "omni/estimator/pose_imu_filter.hpp"

namespace {

using namespace omni::estimator;
constexpr std::uint64_t kMs = 1'000'000;

ImuInput imu_at(std::uint64_t k) {
  const double t = static_cast<double>(k) * 1e-3;
  ImuInput in;
  in.stamp_ns = k * kMs;
  // Hovering with a little vibration: consistent with the poses below, so they are fused.
  in.gyro_frd_rad_s = Eigen::Vector3d(1e-3 * std::sin(50 * t), 1e-3 * std::cos(50 * t), 0.0);
  in.accel_frd_m_s2 =
      Eigen::Vector3d(0.01 * std::cos(70 * t), 0.01 * std::sin(70 * t), -kGravityNed);
  return in;
}

PoseInput pose_at(std::uint64_t stamp_ns, std::uint64_t seq) {
  PoseInput p;
  p.stamp_ns = stamp_ns;
  p.seq = seq;
  p.position_ned_m = Eigen::Vector3d(0.001 * std::sin(1e-9 * static_cast<double>(stamp_ns)), 0, -1);
  return p;
}

// The EKF propagation alone: nominal state and covariance, one 1 ms step.
void BM_EkfPropagate(benchmark::State& state) {
  FilterState s;
  s.P = Covariance::Identity() * 1e-4;
  const ImuNoise noise;
  std::uint64_t k = 0;
  for (auto _ : state) {
    const ImuInput in = imu_at(++k);
    propagate(s, in.gyro_frd_rad_s, in.accel_frd_m_s2, 0.001, noise);
    benchmark::DoNotOptimize(s);
    if (k % 100000 == 0) s.P = Covariance::Identity() * 1e-4;  // keep the numbers tame
  }
}
BENCHMARK(BM_EkfPropagate);

// What the service does per imu when no pose is due: checks, propagation, history, answer.
void BM_PipelineImuNoPose(benchmark::State& state) {
  class Null : public PipelineSink {
   public:
    void state(const omni::msg::VehicleState& s) override { benchmark::DoNotOptimize(s); }
    void status(const omni::msg::EstimatorStatus& s) override { benchmark::DoNotOptimize(s); }
  } sink;
  PipelineConfig cfg;
  cfg.filter.init_poses = 1;
  cfg.filter.lost_after_s = 1e6;  // no pose after the first: stay initialised, never re-anchor
  cfg.filter.degraded_after_s = 1e5;
  EstimatorPipeline est(cfg);
  omni::msg::MocapPose pose{};
  pose.hdr = {0, 0, 1, 1};
  pose.position_ned_m = {0, 0, -1};
  pose.attitude_wxyz = {1, 0, 0, 0};
  pose.tracking_valid = true;
  est.on_mocap(pose, sink);
  std::uint64_t k = 0;
  omni::msg::Imu imu{};
  for (auto _ : state) {
    const ImuInput in = imu_at(k);
    imu.hdr = {in.stamp_ns, in.stamp_ns, ++k, 1};
    for (int i = 0; i < 3; ++i) {
      imu.gyro_frd_rad_s[i] = in.gyro_frd_rad_s[i];
      imu.accel_frd_m_s2[i] = in.accel_frd_m_s2[i];
    }
    est.on_imu(imu, sink);
  }
}
BENCHMARK(BM_PipelineImuNoPose);

// One mocap update: the imu that fuses a pose stamped `latency` ms in the past, so the update,
// the split step at the pose's stamp and the re-propagation of every later step are all in it.
// Between updates the filter runs 7 plain IMU steps untimed, as at 1 kHz IMU / ~120 Hz mocap.
void BM_MocapUpdateWithReplay(benchmark::State& state) {
  const auto latency_us = static_cast<std::uint64_t>(state.range(0));
  FilterConfig cfg;
  cfg.init_poses = 1;
  PoseImuFilter f(cfg);
  std::uint64_t k = 0, seq = 0;
  f.add_pose(pose_at(0, ++seq));
  for (; k < 300; ++k) f.add_imu(imu_at(k));
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < 7; ++i) f.add_imu(imu_at(k++));
    // Stamped between two IMU samples, as a real camera frame is.
    f.add_pose(pose_at(k * kMs - latency_us * 1000 - 300'000, ++seq));
    state.ResumeTiming();
    f.add_imu(imu_at(k++));
  }
  state.counters["fused"] = static_cast<double>(f.counters().fused);
  state.counters["gated"] = static_cast<double>(f.counters().gated);
}
BENCHMARK(BM_MocapUpdateWithReplay)->Arg(0)->Arg(5500)->Arg(10000)->Arg(20000);

}  // namespace

BENCHMARK_MAIN();
