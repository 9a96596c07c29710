#!/usr/bin/env bash
# make bench: every benchmark beside its raw reference, in one run, on this
# machine as it is. Writes BUILD_DIR/bench/results.json (one JSON object per
# line) and prints the tables docs/PERFORMANCE.md carries.
set -euo pipefail
BUILD_DIR=${1:-build/release}
SECONDS_PER_RUN=${OMNI_BENCH_SECONDS:-5}
# The machine is shared and noisy: every path runs REPEATS times, interleaved
# with its reference, and the report takes the median of each figure.
REPEATS=${OMNI_BENCH_REPEATS:-3}
# The whole-graph benchmark measures whole 1 s periods of the HAL's health.
GRAPH_SECONDS=${OMNI_BENCH_GRAPH_SECONDS:-10}
# The real-time graph runs once more with every service on this CPU (omni-launch --cpus),
# beside raw floors pinned the same way: by default the last one this shell may use; "none"
# leaves the pinned runs out.
PIN_CPU=${OMNI_BENCH_PIN_CPU:-$(awk '/^Cpus_allowed_list:/ { n = split($2, a, "[,-]"); print a[n] }' /proc/self/status)}
# Which parts to run (all by default): bus physics sim graph.
SECTIONS=${OMNI_BENCH_SECTIONS:-bus physics sim graph}
want() { [[ " $SECTIONS " == *" $1 "* ]]; }
OUT=$BUILD_DIR/bench/results.json
B=$BUILD_DIR/bench
DOMAIN=${OMNI_BENCH_DOMAIN:-$(( (RANDOM % 50) + 30 ))}
: > "$OUT"

pong_pid=
stop_pong() {
  if [ -n "$pong_pid" ]; then
    kill "$pong_pid" 2>/dev/null || true
    wait "$pong_pid" 2>/dev/null || true
  fi
  pong_pid=
}
trap stop_pong EXIT

# Each backend's raw one-way floor: the bare Fast DDS ping-pong and Cyclone's ddsperf, on the
# same type size, host-only profile and rate. $1 tags the JSON lines with the section they
# belong to, so each table compares against references of its own run. With $2, a CPU list,
# both ends of each ping-pong run pinned there (taskset), as the pinned graph runs.
paced_floors() {
  local tag=$1 cpus=${2:-}
  local pin=()
  if [ -n "$cpus" ]; then pin=(taskset -c "$cpus"); fi
  echo "== raw Fast DDS ping-pong (same type, profile, QoS, rate)${cpus:+, pinned to CPU $cpus}"
  "${pin[@]}" "$B/omni-bench-fastdds-raw" pong --domain $DOMAIN & pong_pid=$!
  sleep 0.5
  "${pin[@]}" "$B/omni-bench-fastdds-raw" ping --domain $DOMAIN --seconds "$SECONDS_PER_RUN" |
    tag_json "$tag" | tee -a "$OUT"
  stop_pong

  echo "== ddsperf ping/pong (Cyclone's own tool, same host-only profile)${cpus:+, pinned to CPU $cpus}"
  export CYCLONEDDS_URI="file://$(pwd)/deploy/dds/cyclonedds-host.xml"
  "${pin[@]}" ddsperf -D $((SECONDS_PER_RUN + 3)) -i $DOMAIN pong > /dev/null 2>&1 & pong_pid=$!
  sleep 0.5
  # 88 bytes: the size of the bus benchmark's sample.
  "${pin[@]}" ddsperf -D $((SECONDS_PER_RUN + 1)) -i $DOMAIN ping 1000Hz size 88 > "$B/ddsperf.txt" 2>&1 || true
  stop_pong
  unset CYCLONEDDS_URI
  python3 bench/ddsperf_summary.py "$B/ddsperf.txt" | tag_json "$tag" | tee -a "$OUT"
}
# The floor of a lockstep hop, each ping sent as the last echo arrives (nobody waits for a timer
# in lockstep): Fast DDS with the QoS of a step's hops (reliable writers read best effort,
# bus::qos::kLockstepChain); ddsperf reliable, its default. $1 as above.
closed_loop_floors() {
  local tag=$1
  echo "== raw Fast DDS ping-pong, a lockstep step's hop, closed loop"
  "$B/omni-bench-fastdds-raw" pong --domain $DOMAIN --lockstep & pong_pid=$!
  sleep 0.5
  "$B/omni-bench-fastdds-raw" ping --domain $DOMAIN --seconds "$SECONDS_PER_RUN" --lockstep \
    --closed-loop | tag_json "$tag" | tee -a "$OUT"
  stop_pong

  echo "== ddsperf ping/pong, closed loop"
  export CYCLONEDDS_URI="file://$(pwd)/deploy/dds/cyclonedds-host.xml"
  # Without a rate ddsperf pings as each pong arrives: reliable (its default), closed loop.
  ddsperf -D $((SECONDS_PER_RUN + 3)) -i $DOMAIN pong > /dev/null 2>&1 & pong_pid=$!
  sleep 0.5
  ddsperf -D $((SECONDS_PER_RUN + 1)) -i $DOMAIN ping size 88 > "$B/ddsperf-closed-loop.txt" 2>&1 || true
  stop_pong
  unset CYCLONEDDS_URI
  python3 bench/ddsperf_summary.py "$B/ddsperf-closed-loop.txt" ddsperf_closed_loop |
    tag_json "$tag" | tee -a "$OUT"
}
tag_json() {
  if [ -n "$1" ]; then sed "s/^{/{\"section\": \"$1\", /"; else cat; fi
}

if want bus; then
for rep in $(seq "$REPEATS"); do
echo "== round $rep of $REPEATS: bus round trip, 1 kHz, ${SECONDS_PER_RUN}s each (domain $DOMAIN)"
for dds in fastdds cyclonedds; do
  for dispatch in inline spin-thread; do
    "$B/omni-bench-bus" pong --dds $dds --domain $DOMAIN --dispatch $dispatch & pong_pid=$!
    sleep 0.5
    "$B/omni-bench-bus" ping --dds $dds --domain $DOMAIN --dispatch $dispatch \
      --seconds "$SECONDS_PER_RUN" | tee -a "$OUT"
    stop_pong
  done
done

paced_floors ""
closed_loop_floors ""
done

echo
python3 bench/report.py "$OUT"
fi

if want physics; then
echo
echo "== physics step (lib/model SimulatorCore), Google Benchmark"
"$B/omni-bench-physics" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$B/physics.json" --benchmark_out_format=json | tail -n +4

echo
echo "== simulated HAL step in-process (sensors, gate, physics), Google Benchmark"
"$B/omni-bench-sim-step" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$B/sim_step.json" --benchmark_out_format=json | tail -n +4
fi

if want sim; then
echo
echo "== lockstep omni-hal-sim through DDS, answered at once by omni-bench-sim-echo"
for dds in fastdds cyclonedds; do
  "$BUILD_DIR/services/hal/sim/omni-hal-sim" --lockstep --qos-profile lockstep --dds $dds \
    --domain $DOMAIN --log-level warn & pong_pid=$!
  "$B/omni-bench-sim-echo" --dds $dds --domain $DOMAIN --seconds "$SECONDS_PER_RUN" | tee -a "$OUT"
  stop_pong
done
fi

if want graph; then
# The whole graph as omni-launch runs deploy/graphs/sim.yaml, armed and hovering, the HAL at
# 1 kHz: latency (the HAL's own origin_ns figure) and CPU in real time, the realtime factor in
# lockstep; each round beside the raw floors of the same run. omni-bench-graph reads only the
# services' health and status topics, and nothing records CSV.
for rep in $(seq "$REPEATS"); do
  echo "== graph round $rep of $REPEATS (domain $DOMAIN), ${GRAPH_SECONDS}s windows; $(uptime)"
  paced_floors graph
  closed_loop_floors graph
  for mode in realtime lockstep; do
    for dds in fastdds cyclonedds; do
      "$B/omni-bench-graph" $mode --dds $dds --domain $DOMAIN --seconds "$GRAPH_SECONDS" \
        --log "$B/graph-$mode-$dds.log" | tee -a "$OUT" || true
    done
  done
  # The real-time pipeline on one CPU: no hop wakes an idle CPU (docs/PERFORMANCE.md).
  if [ "$PIN_CPU" != none ]; then
    paced_floors "graph_pinned_$PIN_CPU" "$PIN_CPU"
    for dds in fastdds cyclonedds; do
      "$B/omni-bench-graph" realtime --dds $dds --domain $DOMAIN --seconds "$GRAPH_SECONDS" \
        --cpus "$PIN_CPU" --log "$B/graph-realtime-$dds-pinned.log" | tee -a "$OUT" || true
    done
  fi
done
echo
python3 bench/report.py "$OUT" graph
fi

# omni-hal-px4's added latency: actuator_command in -> ActuatorMotors out, against the PX4
# emulator in real time (docs/PERFORMANCE.md, "PX4 link").
if [[ -z "${OMNI_BENCH_SECTIONS:-}" || " ${OMNI_BENCH_SECTIONS} " == *" px4 "* ]]; then
echo
echo "== omni-hal-px4: actuator_command -> ActuatorMotors (domain $DOMAIN)"
"$BUILD_DIR/tests/px4/omni-px4-emulator" --domain $DOMAIN --log-level warn & emu_pid=$!
"$BUILD_DIR/services/hal/px4/omni-hal-px4" --domain $DOMAIN --log-level warn & pong_pid=$!
"$B/omni-bench-hal-px4" --domain $DOMAIN --seconds "$SECONDS_PER_RUN" | tee -a "$OUT" || true
stop_pong
kill "$emu_pid" 2>/dev/null || true
wait "$emu_pid" 2>/dev/null || true
fi
