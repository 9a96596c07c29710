#!/usr/bin/env bash
# Installs omnirotor on a companion computer: the binaries and deploy/ data
# (through `cmake --install`), the systemd units with this prefix, and one
# environment file per service. Idempotent: a second run changes nothing, and
# an environment file edited on the vehicle is kept (the new default goes
# beside it as <name>.env.dist). See docs/companion.md.
set -euo pipefail

usage() {
  cat <<'USAGE'
usage: install-companion.sh [options]
  --build-dir DIR   build tree to install the binaries from (default: build/release)
  --prefix DIR      installation prefix (default: /usr/local)
  --sysconfdir DIR  configuration root (default: /etc); env files go to DIR/omnirotor
  --unitdir DIR     systemd unit directory (default: SYSCONFDIR/systemd/system)
  --destdir DIR     stage everything under DIR (packaging; implies --no-systemctl)
  --no-binaries     only the units and environment files
  --no-systemctl    do not create the user, reload systemd or enable anything
  --enable          systemctl enable omni.target (brings the graph up at boot)
  --pipeline-cpus LIST
                    pin estimator, controller, allocator and the HALs to these CPUs
                    (CPUAffinity= drop-ins, e.g. 3 or 2-3); "none" removes the drop-ins
USAGE
}

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BUILD_DIR="$HERE/../build/release"
PREFIX=/usr/local
SYSCONFDIR=/etc
UNITDIR=""
DESTDIR=${DESTDIR:-}
BINARIES=1
SYSTEMCTL=1
ENABLE=0
PIPELINE_CPUS=""

need_value() { [ $# -ge 2 ] && [ -n "$2" ] || { echo "install-companion: $1 needs a value" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) need_value "$@"; BUILD_DIR=$2; shift 2 ;;
    --prefix) need_value "$@"; PREFIX=$2; shift 2 ;;
    --sysconfdir) need_value "$@"; SYSCONFDIR=$2; shift 2 ;;
    --unitdir) need_value "$@"; UNITDIR=$2; shift 2 ;;
    --destdir) need_value "$@"; DESTDIR=$2; shift 2 ;;
    --no-binaries) BINARIES=0; shift ;;
    --no-systemctl) SYSTEMCTL=0; shift ;;
    --enable) ENABLE=1; shift ;;
    --pipeline-cpus) need_value "$@"; PIPELINE_CPUS=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "install-companion: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
for d in "$PREFIX" "$SYSCONFDIR"; do
  case "$d" in /*) ;; *) echo "install-companion: $d: must be an absolute path" >&2; exit 2 ;; esac
done
# The CPUs of a list like 0,2-3, one per line; nothing for a list that is not one.
cpu_list_cpus() {
  [[ "$1" =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] || return 0
  local item first last
  for item in ${1//,/ }; do
    first=${item%-*} last=${item#*-}
    if ((10#$first > 10#$last)); then return 0; fi
    seq $((10#$first)) $((10#$last))
  done
}
if [ -n "$PIPELINE_CPUS" ] && [ "$PIPELINE_CPUS" != none ]; then
  wanted=$(cpu_list_cpus "$PIPELINE_CPUS")
  if [ -z "$wanted" ]; then
    echo "install-companion: --pipeline-cpus: expected a CPU list like 3, 0,2 or 2-3, got '$PIPELINE_CPUS'" >&2
    exit 2
  fi
  # systemd cannot start a unit pinned to a CPU that is not there (a restart loop at every
  # boot), so on the vehicle itself refuse one; a staged install is for another machine.
  if [ -z "$DESTDIR" ] && [ -r /sys/devices/system/cpu/online ]; then
    online_list=$(cat /sys/devices/system/cpu/online)
    online=$(cpu_list_cpus "$online_list")
    for cpu in $wanted; do
      if ! grep -qx "$cpu" <<< "$online"; then
        echo "install-companion: --pipeline-cpus: CPU $cpu is not online here ($online_list)" >&2
        exit 2
      fi
    done
  fi
fi
UNITDIR=${UNITDIR:-$SYSCONFDIR/systemd/system}
[ -n "$DESTDIR" ] && SYSTEMCTL=0

changed=0
say() { echo "install-companion: $*"; }

# Installs $1 as $2 unless $2 already holds exactly that.
put() {
  local src=$1 dst=$2 mode=$3
  if [ -f "$dst" ] && cmp -s "$src" "$dst"; then return; fi
  install -D -m "$mode" "$src" "$dst"
  say "installed $dst"
  changed=$((changed + 1))
}

# The units name /usr/local/bin/omni-* and /etc/omnirotor; they get this
# install's paths. The agent stays where its own installer put it.
render() {
  sed -e "s|/usr/local/bin/omni-|$PREFIX/bin/omni-|g" -e "s|/etc/omnirotor|$SYSCONFDIR/omnirotor|g" "$1"
}

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

if [ "$BINARIES" -eq 1 ]; then
  if [ ! -f "$BUILD_DIR/cmake_install.cmake" ]; then
    echo "install-companion: $BUILD_DIR is not a configured build tree (give --build-dir, or --no-binaries)" >&2
    exit 2
  fi
  if ! DESTDIR="$DESTDIR" cmake --install "$BUILD_DIR" --prefix "$PREFIX" > "$TMP/cmake-install.log" 2>&1; then
    tail -n 20 "$TMP/cmake-install.log" >&2
    echo "install-companion: cmake --install failed; is $BUILD_DIR fully built (make build)?" >&2
    exit 1
  fi
  n=$(grep -c -- '-- Installing:' "$TMP/cmake-install.log" || true)
  [ "$n" -gt 0 ] && say "cmake --install: $n file(s) under $DESTDIR$PREFIX"
  changed=$((changed + n))
fi

for unit in "$HERE"/systemd/*.service "$HERE"/systemd/*.target; do
  render "$unit" > "$TMP/unit"
  put "$TMP/unit" "$DESTDIR$UNITDIR/$(basename "$unit")" 0644
done
for dropin in "$HERE"/systemd/*.d/*.conf; do
  [ -e "$dropin" ] || continue
  render "$dropin" > "$TMP/unit"
  put "$TMP/unit" "$DESTDIR$UNITDIR/$(basename "$(dirname "$dropin")")/$(basename "$dropin")" 0644
done

# The real-time pipeline on one CPU wakes no idle CPU at each hop (docs/companion.md). Only
# when asked: which CPU is free of the agent's serial interrupts is the vehicle's to say.
PIPELINE_SERVICES="estimator controller allocator hal-px4 hal-sim"
if [ "$PIPELINE_CPUS" = none ]; then
  for svc in $PIPELINE_SERVICES; do
    dropin="$DESTDIR$UNITDIR/omni@$svc.service.d/50-cpus.conf"
    if [ -f "$dropin" ]; then
      rm -f "$dropin"
      rmdir --ignore-fail-on-non-empty "$(dirname "$dropin")"
      say "removed $dropin"
      changed=$((changed + 1))
    fi
  done
elif [ -n "$PIPELINE_CPUS" ]; then
  printf '# Written by install-companion.sh --pipeline-cpus.\n[Service]\nCPUAffinity=%s\n' \
    "$PIPELINE_CPUS" > "$TMP/cpus.conf"
  for svc in $PIPELINE_SERVICES; do
    put "$TMP/cpus.conf" "$DESTDIR$UNITDIR/omni@$svc.service.d/50-cpus.conf" 0644
  done
fi

# Environment files are the vehicle's configuration: never overwritten.
ENVDIR="$DESTDIR$SYSCONFDIR/omnirotor"
for env in "$HERE"/env/*.env; do
  dst="$ENVDIR/$(basename "$env")"
  if [ ! -f "$dst" ]; then
    put "$env" "$dst" 0644
  elif ! cmp -s "$env" "$dst"; then
    if [ ! -f "$dst.dist" ] || ! cmp -s "$env" "$dst.dist"; then
      put "$env" "$dst.dist" 0644
      say "kept the local $dst; the shipped default is beside it as $(basename "$dst").dist"
    fi
  fi
done

# The socket buffer maxima the DDS profiles need, applied at once when installed for real.
SYSCTL_CONF="$DESTDIR$SYSCONFDIR/sysctl.d/60-omnirotor.conf"
before=$changed
put "$HERE/sysctl/60-omnirotor.conf" "$SYSCTL_CONF" 0644
if [ "$changed" -gt "$before" ] && [ "$SYSTEMCTL" -eq 1 ] && [ "$(id -u)" -eq 0 ] &&
  command -v sysctl > /dev/null; then
  sysctl -q -p "$SYSCTL_CONF" && say "applied $SYSCTL_CONF"
fi

if [ "$SYSTEMCTL" -eq 1 ] && [ "$(id -u)" -eq 0 ]; then
  if ! getent passwd omni > /dev/null; then
    useradd --system --user-group --no-create-home --home-dir /var/lib/omnirotor \
      --shell /usr/sbin/nologin omni
    say "created system user omni"
    changed=$((changed + 1))
  fi
  if getent group dialout > /dev/null && ! id -nG omni | tr ' ' '\n' | grep -qx dialout; then
    usermod -aG dialout omni
    changed=$((changed + 1))
  fi
  if [ -d /run/systemd/system ] && command -v systemctl > /dev/null; then
    systemctl daemon-reload
    if [ "$ENABLE" -eq 1 ]; then systemctl enable omni.target; fi
  else
    say "systemd is not running here; units installed, nothing reloaded"
  fi
elif [ "$SYSTEMCTL" -eq 1 ]; then
  say "not root: skipped creating the omni user and reloading systemd"
fi

say "$changed change(s)"
