#include "sim_flight.hpp"

#include <cmath>

#include "omni/estimator/rotation.hpp"
#include "omni/hal_sim/sensors/imu_model.hpp"
#include "omni/hal_sim/sensors/imu_sample.hpp"
#include "omni/hal_sim/sensors/mocap_frame.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"

namespace omni::test {
namespace {

struct Sine {
  double amplitude, omega, phase;
  double f(double t) const { return amplitude * std::sin(omega * t + phase); }
  double d(double t) const { return amplitude * omega * std::cos(omega * t + phase); }
  double dd(double t) const { return -amplitude * omega * omega * std::sin(omega * t + phase); }
};

class Collector : public estimator::PipelineSink {
 public:
  void state(const msg::VehicleState& s) override {
    last = s;
    ++states;
  }
  void status(const msg::EstimatorStatus& s) override { statuses.push_back(s); }
  void rejected(const char*, const char*) override { ++rejected_calls; }
  msg::VehicleState last{};
  std::uint64_t states = 0;
  std::vector<msg::EstimatorStatus> statuses;
  std::uint64_t rejected_calls = 0;
};

}  // namespace

FlightConfig::FlightConfig() {
  imu.gyro.initial_bias_frd_rad_s = Eigen::Vector3d(0.004, -0.003, 0.002);
  imu.accel.initial_bias_frd_m_s2 = Eigen::Vector3d(0.05, -0.04, 0.03);
}

hal_sim::TruthSample flight_motion(double t) {
  static constexpr Sine px{1.5, 0.6, 0.0}, py{1.0, 0.8, 0.5}, pz{0.4, 1.1, 0.0};
  static constexpr Sine roll{0.25, 0.9, 0.0}, pitch{0.2, 0.7, 1.0}, yaw_wobble{0.5, 0.4, 0.0};
  static constexpr double kYawRate = 0.3;
  hal_sim::TruthSample s;
  s.t_s = t;
  s.position_ned_m = Eigen::Vector3d(px.f(t), py.f(t), -1.5 + pz.f(t));
  s.velocity_ned_m_s = Eigen::Vector3d(px.d(t), py.d(t), pz.d(t));
  s.acceleration_ned_m_s2 = Eigen::Vector3d(px.dd(t), py.dd(t), pz.dd(t));
  const double phi = roll.f(t), theta = pitch.f(t), psi = kYawRate * t + yaw_wobble.f(t);
  const double dphi = roll.d(t), dtheta = pitch.d(t), dpsi = kYawRate + yaw_wobble.d(t);
  s.attitude = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX());
  // ZYX Euler rates to FRD body rates.
  s.angular_velocity_frd_rad_s =
      Eigen::Vector3d(dphi - dpsi * std::sin(theta),
                      dtheta * std::cos(phi) + dpsi * std::sin(phi) * std::cos(theta),
                      -dtheta * std::sin(phi) + dpsi * std::cos(phi) * std::cos(theta));
  return s;
}

FlightLog fly(const FlightConfig& config, estimator::EstimatorPipeline& pipeline) {
  using namespace estimator::block;
  hal_sim::ImuModel imu_model(config.imu);
  hal_sim::MocapModel mocap_model(config.mocap);
  Collector sink;
  FlightLog log;
  const auto steps = static_cast<std::uint64_t>(std::llround(config.duration_s / config.step_s));
  log.samples.reserve(steps + 1);
  log.nees.reserve(steps + 1);
  std::uint64_t mocap_seq = 0;
  std::uint64_t imu_seq = 0;
  for (std::uint64_t k = 0; k <= steps; ++k) {
    const std::uint64_t t_ns = k * static_cast<std::uint64_t>(std::llround(config.step_s * 1e9));
    const double t = static_cast<double>(t_ns) * 1e-9;
    const hal_sim::TruthSample truth = flight_motion(t);
    mocap_model.sample(truth);
    hal_sim::MocapFrame frame;
    while (mocap_model.pop_ready(t, frame)) {
      msg::MocapPose pose{};
      const auto stamp = static_cast<std::uint64_t>(std::llround(frame.stamp_s * 1e9));
      pose.hdr = {stamp, stamp, ++mocap_seq, config.clock_id};
      for (int i = 0; i < 3; ++i) pose.position_ned_m[i] = frame.position_ned_m[i];
      pose.attitude_wxyz[0] = frame.attitude.w();
      pose.attitude_wxyz[1] = frame.attitude.x();
      pose.attitude_wxyz[2] = frame.attitude.y();
      pose.attitude_wxyz[3] = frame.attitude.z();
      pose.tracking_valid = frame.tracking_valid;
      pose.mean_error_m = frame.mean_error_m;
      pose.rigid_body_id = 1;
      pose.source = msg::MOCAP_SOURCE_SIM;
      if (frame.injected_outlier) ++log.outliers_injected;
      pipeline.on_mocap(pose, sink);
    }
    hal_sim::ImuSample sample;
    if (!imu_model.sample(truth, sample)) continue;
    msg::Imu imu{};
    imu.hdr = {t_ns, t_ns, ++imu_seq, config.clock_id};
    for (int i = 0; i < 3; ++i) {
      imu.gyro_frd_rad_s[i] = sample.gyro_frd_rad_s[i];
      imu.accel_frd_m_s2[i] = sample.accel_frd_m_s2[i];
    }
    imu.mocap_seq = mocap_seq;
    const std::uint64_t before = sink.states;
    pipeline.on_imu(imu, sink);
    if (sink.states == before) continue;  // held (lockstep); the tests here never hold

    FlightSample fs;
    fs.t_s = t;
    fs.truth = truth;
    fs.gyro_bias = imu_model.gyro_bias_frd_rad_s();
    fs.accel_bias = imu_model.accel_bias_frd_m_s2();
    fs.estimate = sink.last;
    fs.filter_history = pipeline.filter().history_size();
    log.samples.push_back(fs);

    double nees = -1.0;
    if (pipeline.filter().initialised()) {
      const estimator::FilterState& st = pipeline.filter().current();
      Eigen::Matrix<double, 9, 1> e;
      e.segment<3>(0) = truth.position_ned_m - st.x.position_ned_m;
      e.segment<3>(3) = truth.velocity_ned_m_s - st.x.velocity_ned_m_s;
      e.segment<3>(6) = estimator::quat_log(st.x.attitude.conjugate() * truth.attitude);
      const Eigen::Matrix<double, 9, 9> P = st.P.topLeftCorner<9, 9>();
      nees = e.dot(P.ldlt().solve(e));
    }
    log.nees.push_back(nees);
  }
  log.statuses = std::move(sink.statuses);
  log.rejected_callbacks = sink.rejected_calls;
  return log;
}

double position_error_m(const FlightSample& s) {
  const Eigen::Vector3d p(s.estimate.position_ned_m[0], s.estimate.position_ned_m[1],
                          s.estimate.position_ned_m[2]);
  return (p - s.truth.position_ned_m).norm();
}

double attitude_error_rad(const FlightSample& s) {
  const Eigen::Quaterniond q(s.estimate.attitude_wxyz[0], s.estimate.attitude_wxyz[1],
                             s.estimate.attitude_wxyz[2], s.estimate.attitude_wxyz[3]);
  return q.angularDistance(s.truth.attitude);
}

ErrorRms rms_after(const FlightLog& log, double from_s) {
  double sp = 0, sv = 0, sa = 0;
  std::size_t n = 0;
  for (const FlightSample& s : log.samples) {
    if (s.t_s < from_s) continue;
    const Eigen::Vector3d v(s.estimate.velocity_ned_m_s[0], s.estimate.velocity_ned_m_s[1],
                            s.estimate.velocity_ned_m_s[2]);
    sp += std::pow(position_error_m(s), 2);
    sv += (v - s.truth.velocity_ned_m_s).squaredNorm();
    sa += std::pow(attitude_error_rad(s), 2);
    ++n;
  }
  if (n == 0) return {1e9, 1e9, 1e9};
  return {std::sqrt(sp / n), std::sqrt(sv / n), std::sqrt(sa / n)};
}

}  // namespace omni::test
