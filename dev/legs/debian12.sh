#!/usr/bin/env bash
# `make test-debian12`: a fresh Debian 12 (bookworm) root made with debootstrap (minbase
# plus git, make and ca-certificates), a clone of this repository's committed HEAD inside,
# every package.xml key installed from Debian (as rosdep install does), and `make demo`
# and `make test` there exactly as a new user runs them.
# Needs root (debootstrap, chroot, mount) and Debian's package archive.
set -euo pipefail
LEG=debian12 SUITE=bookworm
# shellcheck source=dev/legs/fresh_root.sh
. "$(dirname "${BASH_SOURCE[0]}")/fresh_root.sh"
make_root
readme_ros1_with_keys
