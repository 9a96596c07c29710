#ifndef OMNI_BUS_TOPICS_HPP
#define OMNI_BUS_TOPICS_HPP

#include "omni/bus/topic.hpp"
#include "omni/msg/all.hpp"

// Every topic of the graph (DESIGN.md §3), declared once next to the types.
namespace omni::bus::topics {

// Pipeline and sensor streams. A lockstep step's four hops, and the allocator_status the
// controller pairs with the next step, are read best effort by the pipeline
// (qos::kLockstepChain).
inline constexpr Topic<msg::Imu> imu{"imu", qos::kStream, qos::kLockstepChain};
inline constexpr Topic<msg::MocapPose> mocap_pose{"mocap_pose", qos::kStream, qos::kLockstepStream};
inline constexpr Topic<msg::VehicleState> vehicle_state{"vehicle_state", qos::kStream,
                                                        qos::kLockstepChain};
inline constexpr Topic<msg::TrajectorySetpoint> trajectory_setpoint{
    "trajectory_setpoint", qos::kStream, qos::kLockstepStream};
// The reference the controller is tracking (mission, takeoff, hold), once per
// state while not disarmed, so recorders can score tracking against it.
inline constexpr Topic<msg::TrajectorySetpoint> trajectory_reference{
    "trajectory_reference", qos::kStream, qos::kLockstepStream};
inline constexpr Topic<msg::WrenchSetpoint> wrench_setpoint{"wrench_setpoint", qos::kStream,
                                                            qos::kLockstepChain};
inline constexpr Topic<msg::ActuatorCommand> actuator_command{"actuator_command", qos::kStream,
                                                              qos::kLockstepChain};
inline constexpr Topic<msg::ActuatorFeedback> actuator_feedback{"actuator_feedback", qos::kStream,
                                                                qos::kLockstepStream};
inline constexpr Topic<msg::AllocatorStatus> allocator_status{"allocator_status", qos::kStream,
                                                              qos::kLockstepChain};
inline constexpr Topic<msg::EstimatorStatus> estimator_status{"estimator_status", qos::kStream,
                                                              qos::kLockstepStream};
inline constexpr Topic<msg::SimClock> clock{"clock", qos::kStream, qos::kLockstepStream};
inline constexpr Topic<msg::GroundTruth> ground_truth{"ground_truth", qos::kStream,
                                                      qos::kLockstepStream};

// Operator commands.
inline constexpr Topic<msg::Command> command{"command", qos::kCommand, qos::kCommand};
inline constexpr Topic<msg::CommandAck> command_ack{"command_ack", qos::kCommand, qos::kCommand};

// Latched state: a late joiner (omnictl, the launcher) sees it at once.
inline constexpr Topic<msg::Health> health{"health", qos::kLatched, qos::kLatched};
inline constexpr Topic<msg::HalStatus> hal_status{"hal_status", qos::kLatched, qos::kLatched};
inline constexpr Topic<msg::ControllerStatus> controller_status{"controller_status", qos::kLatched,
                                                                qos::kLatched};

}  // namespace omni::bus::topics

#endif  // OMNI_BUS_TOPICS_HPP
