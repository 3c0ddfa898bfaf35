#!/usr/bin/env bash
# `make test-ros2-fresh`: the README's ROS 2 commands on a fresh Debian 12 (bookworm) root
# with nothing of ROS 1 installed before them: a clone of this repository's committed
# HEAD, then `make demo-ros2 && make test-ros2` (Jazzy) exactly as a new user runs them.
# The ROS 2 set-up must install all its own tests and tools use.
# Needs root (debootstrap, chroot, mount), Debian's package archive and PyPI.
set -euo pipefail
LEG=ros2-fresh SUITE=bookworm
# shellcheck source=dev/legs/fresh_root.sh
. "$(dirname "${BASH_SOURCE[0]}")/fresh_root.sh"
make_root
echo "$LEG: in the $SUITE root: git clone, make demo-ros2, make test-ros2"
fresh_root_run 'git clone -q /repo /root/MCtrlNode && cd /root/MCtrlNode
  if python3 -c "import rospy" 2>/dev/null; then echo "$LEG: rospy is there" >&2; exit 1; fi
  make demo-ros2 && make test-ros2'
