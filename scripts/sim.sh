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

# Each run's flights go into a directory of their own, and latest-NAME points at the newest: an
# earlier run's recordings are kept (remove old runs/ directories by hand).
STAMP=$(date -u +%Y%m%dT%H%M%SZ)

fly() {
  local name=$1 mode=$2 allocator=$3 rc=0
  local dir="$STAMP-$name"
  echo "== $name: mode $mode, allocator $allocator, $DDS, domain $DOMAIN, seed $SEED -> $RUNS/$dir"
  "$FLY" --graph deploy/graphs/sim.yaml --vehicle deploy/vehicles/x500-gimbal.yaml \
    --mission deploy/missions/square.yaml --mode "$mode" --allocator "$allocator" \
    --dds "$DDS" --domain "$DOMAIN" --seed "$SEED" --out "$RUNS/$dir" > /dev/null || rc=$?
  # A latest-NAME that is a directory (make sim before it kept its runs) is kept under its time.
  if [ -d "$RUNS/latest-$name" ] && [ ! -L "$RUNS/latest-$name" ]; then
    mv "$RUNS/latest-$name" "$RUNS/before-$STAMP-$name"
  fi
  # A flight refused before it wrote anything leaves the last good link as it was.
  if [ -d "$RUNS/$dir" ]; then ln -sfn "$dir" "$RUNS/latest-$name"; fi
  return $rc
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
