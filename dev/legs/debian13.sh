#!/usr/bin/env bash
# `make test-debian13`: a fresh Debian 13 (trixie) root made with debootstrap (minbase
# plus git, make and ca-certificates), a clone of this repository's committed HEAD inside,
# and `make demo` and `make test` there exactly as a new user runs them.
# Needs root (debootstrap, chroot, mount) and Debian's package archive. Everything it
# mounts is unmounted on every way out; the root is made anew on every run.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
leg="$repo/build/debian13"
root="$leg/root"
SUITE=trixie

fail() { echo "test-debian13: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "needs root (debootstrap, chroot and mount do)"
if ! command -v debootstrap >/dev/null && command -v apt-get >/dev/null; then
  echo "test-debian13: installing debootstrap"
  mkdir -p "$leg"
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; } \
    >"$leg/apt.log" 2>&1 || { tail -20 "$leg/apt.log" >&2; fail "could not install debootstrap"; }
fi
command -v debootstrap >/dev/null || fail "debootstrap is missing: apt-get install debootstrap"
[ -f "/usr/share/debootstrap/scripts/$SUITE" ] || \
  fail "this debootstrap does not know $SUITE: install a newer debootstrap"

unmount_all() {
  local m
  for m in repo sys dev proc; do
    if mountpoint -q "$root/$m" 2>/dev/null; then
      umount -R "$root/$m" 2>/dev/null || umount -R -l "$root/$m"
    fi
  done
}
trap unmount_all EXIT
trap 'exit 130' INT TERM HUP

unmount_all
rm -rf "$root"
mkdir -p "$leg"
echo "test-debian13: debootstrap $SUITE (log: build/debian13/debootstrap.log)"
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

echo "test-debian13: in the $SUITE root: git clone, make demo, make test"
chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  bash -c 'set -e; . /etc/os-release; echo "test-debian13: $PRETTY_NAME"
           git clone -q /repo /root/MCtrlNode && cd /root/MCtrlNode
           make demo && echo "test-debian13: $(python3 --version)" && make test'
