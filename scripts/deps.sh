#!/usr/bin/env bash
# Installs the Debian packages omnirotor builds and runs with. Idempotent: only
# missing packages are installed, and nothing is done when all are present.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format gnuplot-nox python3 procps
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} Debian packages present"
else
  echo "deps: missing: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "deps: installing packages needs root; run: sudo make deps" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "deps: installed ${#missing[@]} package(s)"
fi

# The DDS profiles ask for 4 MiB socket buffers and the kernel silently caps them at its
# maxima: Debian's 208 KiB overflow under a loaded lockstep graph (docs/PERFORMANCE.md,
# "Socket buffers"), and the tests that swap a HAL then crawl. Raised only, never lowered (a key
# already higher keeps its value), and kept across boots the way deploy/install-companion.sh
# keeps them on a vehicle (deploy/sysctl/60-omnirotor.conf).
want=4194304
conf=""
low=0
for key in rmem_max wmem_max; do
  have=$(cat "/proc/sys/net/core/$key" 2>/dev/null || true)
  case "$have" in
    '' | *[!0-9]*) continue ;;  # not readable here: nothing to judge
  esac
  if [ "$have" -lt "$want" ]; then
    low=1
    have=$want
  fi
  conf+="net.core.$key = $have"$'\n'
done
SYSCTL=$(command -v sysctl || echo /usr/sbin/sysctl)  # `su` without `-` leaves sbin off PATH
if [ "$low" -eq 1 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "deps: net.core.rmem_max/wmem_max are under 4 MiB; as root: sudo make deps" >&2
  elif printf '# omnirotor (scripts/deps.sh): room for the DDS profiles%s 4 MiB socket buffers\n%s' \
    "'" "$conf" > /etc/sysctl.d/60-omnirotor.conf &&
    "$SYSCTL" -q -p /etc/sysctl.d/60-omnirotor.conf; then
    echo "deps: socket buffer maxima raised to 4 MiB (/etc/sysctl.d/60-omnirotor.conf)"
  else
    # A container may not own the host's network sysctls; the tests still run, slower.
    echo "deps: could not raise net.core.rmem_max/wmem_max to 4 MiB here" >&2
  fi
fi
