#!/usr/bin/env bash
# make sim, for now: start the four services on a private DDS domain, show the
# graph's health as omnictl sees it, then stop everything in reverse order.
set -euo pipefail
BUILD_DIR=${1:-build/release}
DOMAIN=${OMNI_DOMAIN:-$(( (RANDOM % 80) + 20 ))}
DDS=${OMNI_DDS:-fastdds}
export OMNI_DOMAIN=$DOMAIN OMNI_DDS=$DDS

SERVICES=(
  "hal-sim:services/hal/sim/omni-hal-sim"
  "estimator:services/estimator/omni-estimator"
  "controller:services/controller/omni-controller"
  "allocator:services/allocator/omni-allocator"
)
PIDS=()
cleanup() {
  for (( i=${#PIDS[@]}-1; i>=0; i-- )); do kill -TERM "${PIDS[$i]}" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT INT TERM

echo "== starting the graph on $DDS, DDS domain $DOMAIN"
for entry in "${SERVICES[@]}"; do
  name=${entry%%:*}
  bin=$BUILD_DIR/${entry#*:}
  # Process substitution, so $! is the service itself and not the prefixer.
  "$bin" > >(sed -u "s/^/[$name] /") 2>&1 &
  PIDS+=($!)
done

echo "== omnictl status"
set +e
"$BUILD_DIR/tools/omnictl/omnictl" status --expect ${#SERVICES[@]} --timeout 20
rc=$?
set -e
echo "== stopping"
cleanup
PIDS=()
trap - EXIT
if [ $rc -eq 0 ]; then echo "== all ${#SERVICES[@]} services were healthy"; else echo "== graph not healthy (omnictl exit $rc)"; fi
exit $rc
