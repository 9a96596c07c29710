#!/usr/bin/env bash
# UDP datagrams the kernel dropped for want of socket buffer during one seeded lockstep flight
# (omni-fly, the square, Fast DDS), with the Fast DDS profile of an earlier commit against the
# one in deploy/dds, on this machine with two busy loops beside it (the load of a CI run).
# Usage: bench/socket_buffers.sh [BUILD_DIR [ROUNDS [OLD_COMMIT]]]
# The drops are /proc/net/snmp's Udp RcvbufErrors, machine-wide: run it on an otherwise idle
# machine. OLD_COMMIT defaults to 7454d59, the last with the 208 KiB default buffers.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build/release}
ROUNDS=${2:-3}
OLD=${3:-7454d59}
OLD_DIR=$(mktemp -d)
HOGS=()
cleanup() {
  for p in "${HOGS[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -rf "$OLD_DIR"
}
trap cleanup EXIT
git show "$OLD:deploy/dds/fastdds-host.xml" > "$OLD_DIR/fastdds-host.xml"
cp deploy/dds/cyclonedds-host.xml "$OLD_DIR/"
drops() { awk '/^Udp:/ { v = $6 } END { print v }' /proc/net/snmp; }
for _ in 1 2; do
  yes > /dev/null &
  HOGS+=($!)
done
printf '%-8s %5s %8s %10s %8s %7s\n' profile round drops completed wall_s missed
for i in $(seq 1 "$ROUNDS"); do
  for v in old new; do
    out="$OLD_DIR/fly-$v-$i"
    before=$(drops)
    if [ "$v" = old ]; then dir=$OLD_DIR; else dir=$PWD/deploy/dds; fi
    OMNI_DDS_PROFILE_DIR=$dir "$BUILD_DIR/tools/fly/omni-fly" --domain "${OMNI_BENCH_DOMAIN:-81}" \
      --out "$out" --no-plots --timeout-s 300 --seed 7 > "$out.log" 2>&1 || true
    after=$(drops)
    python3 - "$v" "$i" "$((after - before))" "$out/report.json" <<'PY'
import json, sys
v, i, d, path = sys.argv[1:]
try:
    r = json.load(open(path))
    print(f"{v:<8} {i:>5} {d:>8} {str(r['completed']):>10} {r['wall_time_s']:>8.1f} {r['missed_steps']:>7}")
except (OSError, ValueError, KeyError):
    print(f"{v:<8} {i:>5} {d:>8} {'no report':>10}")
PY
  done
done
