# The flight stack on the simulated vehicle: `make sim`, omni-fly and the
# integration tests run this graph.
#
#   omni-launch deploy/graphs/sim.yaml [--dds cyclonedds] [--domain N]
#       [--qos-profile lockstep --arg hal-sim=--lockstep] [--arg hal-sim=--seed=7]
#
# Binaries are bare names, searched in --bin-dir, OMNI_BIN_PATH, omni-launch's
# own directory, the build tree it was built in, then PATH; so the same file
# runs from a build tree and from an installed prefix.
graph: sim
dds: fastdds
domain: 0
qos_profile: realtime

defaults:
  # A crash comes back; a service stopped on purpose (SIGTERM, exit 0) stays
  # down, so a HAL can be swapped by hand while the rest keeps running.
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

  # Last up, first down: the pipeline is listening before the first IMU
  # sample, which a lockstep HAL would otherwise count as a missed step.
  - name: hal-sim
    binary: omni-hal-sim
    after: [estimator, controller, allocator]
