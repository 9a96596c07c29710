# The flight stack on the companion computer, flying a real Pixhawk through
# PX4's uXRCE-DDS client (see docs/companion.md). Under systemd the same
# processes run as omni@<name>.service instead; use one or the other.
#
#   omni-launch /usr/local/share/omnirotor/graphs/companion.yaml
#
# OMNI_PX4_SERIAL and OMNI_PX4_BAUD choose the link to the flight controller.
# To keep the real-time pipeline on one CPU ("Keeping the pipeline on one CPU"
# in docs/companion.md), give the four omnirotor services `cpus: "3"` (a CPU
# free of the serial port's interrupts); `--cpus 3` would pin the agent too.
graph: companion
dds: fastdds
domain: 0
qos_profile: realtime

defaults:
  # On a vehicle everything comes back, quickly at first; the HAL's own
  # watchdog has already handed control to PX4's fallback by then.
  restart: always
  backoff: {initial_s: 0.2, max_s: 5.0, reset_after_s: 60.0}
  health_timeout_s: 30
  stop_timeout_s: 5

services:
  # The Micro XRCE-DDS Agent (not a Debian package; docs/companion.md) puts
  # PX4's uORB topics on DDS. It reports no omnirotor health.
  - name: xrce-agent
    binary: MicroXRCEAgent
    args: [serial, --dev, "${OMNI_PX4_SERIAL:-/dev/ttyAMA0}", -b, "${OMNI_PX4_BAUD:-921600}"]
    health: false
    ready_after_s: 1.0

  - name: estimator
    binary: omni-estimator

  - name: controller
    binary: omni-controller

  - name: allocator
    binary: omni-allocator

  - name: hal-px4
    binary: omni-hal-px4
    after: [xrce-agent, estimator, controller, allocator]
