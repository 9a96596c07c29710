#ifndef OMNI_HAL_SIM_FALLBACK_LANDER_HPP
#define OMNI_HAL_SIM_FALLBACK_LANDER_HPP

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/model/actuator_model.hpp"
#include "omni/model/rigid_body_state.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::hal_sim {

// What PX4 does when offboard control is lost with COM_OBL_RC_ACT = Land
// (DESIGN.md §7, §8), emulated on the simulator's ground truth as PX4 would
// on its EKF: it flies the airframe as a conventional multirotor, tilts
// neutral, holds the position and yaw where it took over, and descends at
// MPC_LAND_SPEED (0.7 m/s) until the ground carries it; then the motors stop.
//
// Method: velocity P (PX4's MPC_XY_VEL_P / MPC_Z_VEL_P defaults) to an
// acceleration, tilt-limited; body z along the thrust vector with the held
// yaw (PX4's bodyzToAttitude); attitude P and rate P as angular-acceleration
// gains times J; the torques and the collective thrust go to the vertical
// rotor forces through the minimum-norm inverse of the tilt-free columns of
// the effectiveness matrix, clamped to the thrust range. Limits: no
// integrators, so a steady disturbance leaves a position offset; it is a
// landing, not a flight controller.
struct FallbackLanderOptions {
  double land_speed_m_s = 0.7;  // PX4 MPC_LAND_SPEED
  double max_horizontal_speed_m_s = 1.0;
  double position_gain_1_s = 0.95;    // PX4 MPC_XY_P
  double velocity_gain_xy_1_s = 1.8;  // PX4 MPC_XY_VEL_P_ACC
  double velocity_gain_z_1_s = 4.0;   // PX4 MPC_Z_VEL_P_ACC
  double max_tilt_rad = 0.35;         // 20 degrees
  double attitude_gain_1_s = 6.5;     // PX4 MC_ROLL_P
  double rate_gain_1_s = 25.0;        // angular-acceleration form of MC_ROLLRATE_P
  double settle_on_ground_s = 0.5;    // motors stop after resting this long
};

class FallbackLander {
 public:
  explicit FallbackLander(const model::VehicleSpec& vehicle, const FallbackLanderOptions& o = {});

  // Takes over from the state of this moment.
  void engage(const model::RigidBodyState& truth);
  void disengage() { engaged_ = false; }
  bool engaged() const { return engaged_; }
  // True once it has landed and stopped the motors; the vehicle is disarmed.
  bool landed() const { return landed_; }

  // The command for the next step. `on_ground` is the ground contact's view.
  void command(const model::RigidBodyState& truth, bool on_ground, double dt_s,
               model::ActuatorCommand& out);

 private:
  model::VehicleSpec vehicle_;
  FallbackLanderOptions options_;
  Eigen::MatrixXd inverse_;  // N x 4: (tau_x, tau_y, tau_z, f_z) -> vertical rotor forces
  Eigen::Vector4d demand_ = Eigen::Vector4d::Zero();
  Eigen::VectorXd vertical_;
  Eigen::Vector3d hold_position_ned_m_ = Eigen::Vector3d::Zero();
  double hold_yaw_rad_ = 0.0;
  double on_ground_s_ = 0.0;
  bool engaged_ = false;
  bool landed_ = false;
};

}  // namespace omni::hal_sim

#endif
