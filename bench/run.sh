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
OUT=$BUILD_DIR/bench/results.json
B=$BUILD_DIR/bench
DOMAIN=$(( (RANDOM % 50) + 30 ))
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

echo "== raw Fast DDS ping-pong (same type, profile, QoS, rate)"
"$B/omni-bench-fastdds-raw" pong --domain $DOMAIN & pong_pid=$!
sleep 0.5
"$B/omni-bench-fastdds-raw" ping --domain $DOMAIN --seconds "$SECONDS_PER_RUN" | tee -a "$OUT"
stop_pong

echo "== ddsperf ping/pong (Cyclone's own tool, same host-only profile)"
export CYCLONEDDS_URI="file://$(pwd)/deploy/dds/cyclonedds-host.xml"
ddsperf -D $((SECONDS_PER_RUN + 3)) -i $DOMAIN pong > /dev/null 2>&1 & pong_pid=$!
sleep 0.5
# 88 bytes: the size of the bus benchmark's sample.
ddsperf -D $((SECONDS_PER_RUN + 1)) -i $DOMAIN ping 1000Hz size 88 > "$B/ddsperf.txt" 2>&1 || true
stop_pong
unset CYCLONEDDS_URI
python3 bench/ddsperf_summary.py "$B/ddsperf.txt" | tee -a "$OUT"
done

echo
python3 bench/report.py "$OUT"

echo
echo "== physics step (lib/model SimulatorCore), Google Benchmark"
"$B/omni-bench-physics" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$B/physics.json" --benchmark_out_format=json | tail -n +4

echo
echo "== simulated HAL step in-process (sensors, gate, physics), Google Benchmark"
"$B/omni-bench-sim-step" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$B/sim_step.json" --benchmark_out_format=json | tail -n +4

echo
echo "== lockstep omni-hal-sim through DDS, answered at once by omni-bench-sim-echo"
for dds in fastdds cyclonedds; do
  "$BUILD_DIR/services/hal/sim/omni-hal-sim" --lockstep --qos-profile lockstep --dds $dds \
    --domain $DOMAIN --log-level warn & pong_pid=$!
  "$B/omni-bench-sim-echo" --dds $dds --domain $DOMAIN --seconds "$SECONDS_PER_RUN" | tee -a "$OUT"
  stop_pong
done
