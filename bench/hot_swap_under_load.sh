#!/usr/bin/env bash
# How often the HAL hot-swap flight (HalSwap.SimToSim: omni-fly --attach on a running graph, a
# late joiner to every lockstep writer) completes with busy loops beside it, and what it costs
# omni-fly's process in CPU. One line per round: the test's result, its wall time, and
# omni-fly's CPU seconds per wall second over the test.
# Usage: bench/hot_swap_under_load.sh [BUILD_DIR [ROUNDS [BUSY_LOOPS]]]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=$(realpath "${1:-build/release}")
ROUNDS=${2:-6}
LOOPS=${3:-3}
HOGS=()
cleanup() { for p in "${HOGS[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
for _ in $(seq 1 "$LOOPS"); do
  yes > /dev/null &
  HOGS+=($!)
done
tick=$(getconf CLK_TCK)
printf '%-5s %-7s %7s %12s\n' round result wall_s fly_cpu_per_s
passed=0
for i in $(seq 1 "$ROUNDS"); do
  start=$(date +%s.%N)
  (cd "$BUILD_DIR" && ctest -R 'HalSwap.SimToSim' > /dev/null 2>&1) &
  test_pid=$!
  # omni-fly's utime+stime, sampled until it exits (the last sample stands for its total).
  cpu=0
  while kill -0 "$test_pid" 2>/dev/null; do
    p=$(pgrep -x omni-fly | head -1 || true)
    if [ -n "$p" ]; then
      t=$(awk '{ print $14 + $15 }' "/proc/$p/stat" 2>/dev/null || echo "")
      [ -n "$t" ] && cpu=$t
    fi
    sleep 0.5
  done
  if wait "$test_pid"; then result=passed; passed=$((passed + 1)); else result=FAILED; fi
  awk -v i="$i" -v r="$result" -v s="$start" -v e="$(date +%s.%N)" -v c="$cpu" -v t="$tick" \
    'BEGIN { w = e - s; printf "%-5s %-7s %7.1f %12.2f\n", i, r, w, c / t / w }'
done
echo "passed $passed of $ROUNDS with $LOOPS busy loops"
