#!/usr/bin/env bash
# make sim: the paper's experiment in simulation. omni-fly flies deploy/missions/square.yaml
# with the X500-gimbal twice through the whole graph in lockstep - conventional (tilts locked,
# the paper's baseline) and omni (pseudo-inverse, level attitude) - then overlays the two.
set -euo pipefail
BUILD_DIR=${1:-build/release}
DOMAIN=${OMNI_DOMAIN:-$(( (RANDOM % 80) + 20 ))}
DDS=${OMNI_DDS:-fastdds}
SEED=${OMNI_SEED:-1}
FLY=$BUILD_DIR/tools/fly/omni-fly
RUNS=runs
mkdir -p "$RUNS"

fly() {
  local name=$1 mode=$2 allocator=$3
  echo "== $name: mode $mode, allocator $allocator, $DDS, domain $DOMAIN, seed $SEED"
  rm -rf "$RUNS/latest-$name"
  "$FLY" --graph deploy/graphs/sim.yaml --vehicle deploy/vehicles/x500-gimbal.yaml \
    --mission deploy/missions/square.yaml --mode "$mode" --allocator "$allocator" \
    --dds "$DDS" --domain "$DOMAIN" --seed "$SEED" --out "$RUNS/latest-$name" > /dev/null
}

status=0
fly conventional conventional conventional || status=$?
fly omni omni pseudo_inverse || status=$?
echo
"$FLY" --compare "$RUNS/latest-conventional" --compare "$RUNS/latest-omni" --out "$RUNS/compare" \
  || status=$?
echo
echo "Recordings, report.json and plots: $RUNS/latest-conventional/ $RUNS/latest-omni/"
echo "Overlays: $RUNS/compare/compare_roll.png compare_pitch.png compare_track.png"
exit $status
