# Sourced by the fresh-root legs: make a Debian root with debootstrap (minbase plus git,
# make and ca-certificates), bind this repository read-only at /repo, and run a script
# there as a new user's shell would. Everything it mounts is unmounted on every way out;
# the root is made anew on every run. The caller sets LEG (its name) and SUITE.
#   fresh_root_run 'git clone -q /repo /root/MCtrlNode && cd /root/MCtrlNode && make demo'
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
leg="$repo/build/$LEG"
root="$leg/root"

fail() { echo "$LEG: $*" >&2; exit 1; }

ensure_debootstrap() {
  [ "$(id -u)" -eq 0 ] || fail "needs root (debootstrap, chroot and mount do)"
  if ! command -v debootstrap >/dev/null && command -v apt-get >/dev/null; then
    echo "$LEG: installing debootstrap"
    mkdir -p "$leg"
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; } \
      >"$leg/apt.log" 2>&1 || { tail -20 "$leg/apt.log" >&2; fail "could not install debootstrap"; }
  fi
  command -v debootstrap >/dev/null || fail "debootstrap is missing: apt-get install debootstrap"
  [ -f "/usr/share/debootstrap/scripts/$SUITE" ] || \
    fail "this debootstrap does not know $SUITE: install a newer debootstrap"
}

unmount_all() {
  local m
  for m in repo sys dev proc; do
    if mountpoint -q "$root/$m" 2>/dev/null; then
      umount -R "$root/$m" 2>/dev/null || umount -R -l "$root/$m"
    fi
  done
}

make_root() {
  ensure_debootstrap
  trap unmount_all EXIT
  trap 'exit 130' INT TERM HUP
  unmount_all
  rm -rf "$root"
  mkdir -p "$leg"
  echo "$LEG: debootstrap $SUITE (log: build/$LEG/debootstrap.log)"
  debootstrap --variant=minbase --include=git,make,ca-certificates "$SUITE" "$root" \
    >"$leg/debootstrap.log" 2>&1 || { tail -20 "$leg/debootstrap.log" >&2; fail "debootstrap failed"; }
  # What every installed machine has and a minbase root lacks.
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  cp /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/ca-certificates.crt"
  printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' >"$root/etc/hosts"
  mount -t proc proc "$root/proc"
  mount --rbind /dev "$root/dev" && mount --make-rslave "$root/dev"
  mount --rbind /sys "$root/sys" && mount --make-rslave "$root/sys"
  mkdir -p "$root/repo"
  mount --bind "$repo" "$root/repo" && mount -o remount,bind,ro "$root/repo"
}

# Run bash -c "$1" in the root with a clean environment, as a login would have it.
fresh_root_run() {
  chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LEG="$LEG" \
    bash -c "set -e; . /etc/os-release; echo \"\$LEG: \$PRETTY_NAME\"; $1"
}

# The README's ROS 1 commands in the root, as a user with a ROS desktop runs them: every
# package.xml key installed from Debian first (dev/rosdep_install.sh, as rosdep install
# does), then a clone, `make demo` and `make test`.
readme_ros1_with_keys() {
  echo "$LEG: in the $SUITE root: git clone, package.xml's keys (rosdep), make demo, make test"
  fresh_root_run 'git clone -q /repo /root/MCtrlNode && cd /root/MCtrlNode
    bash dev/rosdep_install.sh
    make demo && echo "$LEG: $(python3 --version)" && make test'
}
