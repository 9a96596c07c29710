#ifndef OMNI_TESTS_CONTROLLER_CLOSED_LOOP_HPP
#define OMNI_TESTS_CONTROLLER_CLOSED_LOOP_HPP

// The cascade flying lib/model's rigid body with an ideal allocator: the
// requested body wrench is applied exactly, so any tilt or error seen is the
// controller's own.

#include <algorithm>
#include <functional>
#include <string>

#include "omni/controller/attitude_control.hpp"
#include "omni/controller/cascade.hpp"
#include "omni/model/rigid_body_dynamics.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::controller::test {

inline model::VehicleSpec x500() {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                  "/deploy/vehicles/x500-gimbal.yaml");
}

// The deployed tuning of that vehicle.
inline ControllerConfig x500_config() {
  return load_controller_config(std::string(OMNI_SOURCE_DIR) +
                                "/deploy/controllers/x500-gimbal.yaml");
}

struct Trace {
  double max_tilt_rad = 0.0;
  double max_overshoot_m = 0.0;  // beyond the target along the step
  double settle_time_s = -1.0;   // last time the error left the band
  model::RigidBodyState final;
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const model::VehicleSpec& vehicle)
      : cascade(derive_limits(vehicle)), dynamics_(params(vehicle)) {
    state.position_ned_m = Eigen::Vector3d(0.0, 0.0, -1.5);
  }

  // Flies `seconds` at 1 kHz toward `ref`; `axis_error` gives the tracked
  // error (signed along the step) and `band` the settling band.
  Trace run(const Reference& ref, double seconds, std::uint8_t mode,
            const std::function<double(const model::RigidBodyState&)>& axis_error, double band) {
    Trace t;
    const double dt = 1e-3;
    const int steps = static_cast<int>(seconds / dt);
    for (int k = 0; k < steps; ++k) {
      Estimate est;
      est.position_ned_m = state.position_ned_m;
      est.velocity_ned_m_s = state.velocity_ned_m_s;
      est.attitude = state.attitude;
      est.rate_frd_rad_s = state.angular_velocity_frd_rad_s;
      const auto& out = cascade.update(config, mode, ref, est, dt, AllocatorFeedback{});
      model::Wrench w{out.wrench.force_frd_n, out.wrench.torque_frd_nm};
      dynamics_.step(state, w, model::Disturbance{}, dt);
      t.max_tilt_rad = std::max(t.max_tilt_rad, tilt_of(state.attitude));
      const double e = axis_error(state);
      t.max_overshoot_m = std::max(t.max_overshoot_m, -e);
      if (std::abs(e) > band) t.settle_time_s = (k + 1) * dt;
    }
    t.final = state;
    return t;
  }

  ControllerConfig config = x500_config();
  Cascade cascade;
  model::RigidBodyState state;

 private:
  static model::RigidBodyParams params(const model::VehicleSpec& v) {
    auto p = model::RigidBodyParams::from_vehicle(v);
    p.com_offset_frd_m.setZero();
    return p;
  }
  model::RigidBodyDynamics dynamics_;
};

}  // namespace omni::controller::test

#endif
