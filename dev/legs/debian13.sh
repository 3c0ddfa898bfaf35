#!/usr/bin/env bash
# `make test-debian13`: a fresh Debian 13 (trixie) root made with debootstrap (minbase
# plus git, make and ca-certificates), a clone of this repository's committed HEAD inside,
# and `make demo` and `make test` there exactly as a new user runs them.
# Needs root (debootstrap, chroot, mount) and Debian's package archive.
set -euo pipefail
LEG=debian13 SUITE=trixie
# shellcheck source=dev/legs/fresh_root.sh
. "$(dirname "${BASH_SOURCE[0]}")/fresh_root.sh"
make_root
echo "$LEG: in the $SUITE root: git clone, make demo, make test"
fresh_root_run 'git clone -q /repo /root/MCtrlNode && cd /root/MCtrlNode
  make demo && echo "$LEG: $(python3 --version)" && make test'
