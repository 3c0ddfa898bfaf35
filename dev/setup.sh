#!/usr/bin/env bash
# Idempotent set-up for `make demo` / `make test`:
#   1. ROS 1: /opt/ros/noetic on Ubuntu 20.04, or Debian 12's own packages (installed here);
#   2. the test venv (.venv, sees the system's rospy);
#   3. a private catkin workspace (build/ws, git-ignored) with MCtrlNode and dgvmsg.
# Quiet when there is nothing to do; every step's log is kept under build/.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$repo/build"
ws="$build/ws"
venv="$repo/.venv"
# ROS tools must run on the system Python (a pyenv/conda python3 cannot see rospy).
export PATH="/usr/bin:/bin:$PATH"
mkdir -p "$build"

say() { echo "setup: $*" >&2; }
die() { echo "setup: $*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else die "need root to run: $* (no sudo here)"; fi
}

# --- 1. ROS ------------------------------------------------------------------------------
NOETIC=/opt/ros/noetic/setup.bash
DEBIAN_PKGS="python3-rospy python3-rostopic python3-roslaunch python3-rosbag python3-rosmsg
  python3-rosnode python3-rosmaster python3-rosparam python3-rosservice rosbash catkin
  ros-message-generation ros-message-runtime python3-std-msgs ros-std-msgs libstd-msgs-dev
  python3-serial python3-venv python3-pip python3-geometry-msgs python3-nav-msgs
  python3-sensor-msgs python3-diagnostic-msgs python3-diagnostic-updater python3-tf2-ros
  python3-std-srvs tmux"
NOETIC_PKGS="ros-noetic-rospy ros-noetic-rostopic ros-noetic-roslaunch ros-noetic-rosbag
  ros-noetic-rosmsg ros-noetic-rosnode ros-noetic-rosbash ros-noetic-catkin
  ros-noetic-message-generation ros-noetic-message-runtime ros-noetic-std-msgs
  ros-noetic-geometry-msgs ros-noetic-nav-msgs ros-noetic-sensor-msgs ros-noetic-std-srvs
  ros-noetic-diagnostic-msgs ros-noetic-diagnostic-updater ros-noetic-tf2-ros
  python3-serial python3-venv python3-pip"

missing_pkgs() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

if [ -f "$NOETIC" ]; then
  pkgs=$NOETIC_PKGS
elif [ -f /etc/debian_version ] && grep -qE '^VERSION_ID="?12' /etc/os-release 2>/dev/null; then
  pkgs=$DEBIAN_PKGS
else
  pkgs=""
  command -v roscore >/dev/null || die "no ROS 1 found: install ROS Noetic (Ubuntu 20.04) or use Debian 12, see README.md"
fi
if [ -n "$pkgs" ]; then
  # shellcheck disable=SC2086
  need=$(missing_pkgs $pkgs | tr '\n' ' ')
  if [ -n "${need// /}" ]; then
    say "installing $need"
    export DEBIAN_FRONTEND=noninteractive
    # shellcheck disable=SC2086
    { as_root apt-get update -qq && as_root apt-get install -y -qq $need; } >"$build/apt.log" 2>&1 \
      || { tail -20 "$build/apt.log" >&2; die "apt-get failed (log: build/apt.log)"; }
  fi
fi
# shellcheck disable=SC1090
[ -f "$NOETIC" ] && source "$NOETIC"

# --- 2. test venv ------------------------------------------------------------------------
req="$repo/test/requirements.txt"
stamp="$venv/.requirements.stamp"
if [ ! -x "$venv/bin/python" ]; then
  say "creating the test venv in .venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv" >"$build/venv.log" 2>&1 \
    || { cat "$build/venv.log" >&2; die "cannot create the venv"; }
fi
if [ ! -f "$stamp" ] || [ "$req" -nt "$stamp" ]; then
  say "installing test packages ($(tr '\n' ' ' <"$req"))"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req" >"$build/pip.log" 2>&1 \
    || { tail -20 "$build/pip.log" >&2; die "pip install failed (log: build/pip.log)"; }
  touch "$stamp"
fi
# The coverage-guided fuzzer is optional: where no wheel exists, fuzz_parser.py uses hypothesis.
if [ ! -f "$venv/.atheris.stamp" ]; then
  "$venv/bin/python" -m pip install -q --disable-pip-version-check atheris >"$build/atheris.log" 2>&1 \
    || say "atheris does not install here: the fuzzer falls back to hypothesis"
  touch "$venv/.atheris.stamp"
fi

# --- 3. private catkin workspace -----------------------------------------------------------
# build/ws/src/MCtrlNode is a real folder of links to the repository's entries (not a
# link to the repository itself, which holds build/): rosrun searches the package folder
# and would otherwise find the workspace again inside it, as a loop and a second copy.
pkg="$ws/src/MCtrlNode"
mkdir -p "$pkg"
ln -sfn "$repo/dgvmsg" "$ws/src/dgvmsg"
for entry in "$repo"/* "$repo"/.[!.]*; do
  name=$(basename "$entry")
  case "$name" in build|dgvmsg|dev|.git|.venv|.ci|.pytest_cache|.hypothesis|'.[!.]*') continue ;; esac
  [ -e "$entry" ] && ln -sfn "$entry" "$pkg/$name"
done
for link in "$pkg"/*; do   # drop links to entries that were removed
  [ -L "$link" ] && [ ! -e "$link" ] && rm -f "$link"
done
if ! (cd "$ws" && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release) \
    >"$build/catkin.log" 2>&1; then
  tail -30 "$build/catkin.log" >&2
  die "catkin_make failed (log: build/catkin.log)"
fi
