# The flight stack through omni-hal-px4, with omni-px4-emulator playing PX4
# 1.16 behind the uXRCE-DDS agent (tests/px4, a test double, not installed):
# the whole graph flies as it would on the vehicle, PX4's bridge topics and
# rules included, in lockstep the way PX4 pairs data (docs/px4.md).
#
#   omni-fly --graph deploy/graphs/px4-emulated.yaml --out runs/px4
#       (omni-fly gives hal-px4 and px4-emulator --lockstep, the emulator
#        --seed/--scenario, and finds the emulator through --bin-dir:)
#   OMNI_BIN_PATH=build/release/tests/px4 omni-fly --graph ...
#   omni-launch deploy/graphs/px4-emulated.yaml --bin-dir build/release/tests/px4
#       [--qos-profile lockstep --arg hal-px4=--lockstep --arg px4-emulator=--lockstep]
graph: px4-emulated
dds: fastdds
domain: 0
qos_profile: realtime

defaults:
  # A service stopped on purpose stays down, as in sim.yaml.
  restart: on-failure
  backoff: {initial_s: 0.2, max_s: 5.0, reset_after_s: 30.0}
  health_timeout_s: 30
  stop_timeout_s: 5

services:
  - name: estimator
    binary: omni-estimator

  - name: controller
    binary: omni-controller

  - name: allocator
    binary: omni-allocator

  - name: hal-px4
    binary: omni-hal-px4
    after: [estimator, controller, allocator]

  # Last up, first down: omni-hal-px4 is listening before the first
  # SensorCombined. IMU_INTEG_RATE 250 Hz (PX4 offers 100-1000; 200 is its
  # default, 250 divides the 1 ms physics step).
  - name: px4-emulator
    binary: omni-px4-emulator
    args: [--imu-rate-hz, "250"]
    after: [hal-px4]
