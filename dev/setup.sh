#!/usr/bin/env bash
# Idempotent set-up for `make demo` / `make test`:
#   1. ROS 1: an existing /opt/ros/noetic (Ubuntu 20.04) or /opt/ros/one (ROS-O), with the
#      few packages we need installed if missing; otherwise Debian's own ROS 1 packages
#      where apt can install them (Debian 12, Debian 13, Ubuntu 22.04/24.04);
#   2. the test venv (.venv, sees the system's rospy);
#   3. a private catkin workspace (build/ws, git-ignored) with MCtrlNode and dgvmsg.
# Quiet when there is nothing to do; every step's log is kept under build/.
# The Python 3.8 leg (dev/legs/py38.sh) sets these; nobody else needs to:
#   MCTRL_PYTHON  interpreter of the workspace and the node   (default /usr/bin/python3)
#   MCTRL_VENV    the test venv                               (default .venv)
#   MCTRL_WS      the private workspace                        (default build/ws)
#   MCTRL_REQUIREMENTS  pip requirements of the venv          (default test/requirements.txt)
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$repo/build"
ws="${MCTRL_WS:-$build/ws}"
venv="${MCTRL_VENV:-$repo/.venv}"
python="${MCTRL_PYTHON:-/usr/bin/python3}"
req="${MCTRL_REQUIREMENTS:-$repo/test/requirements.txt}"
# ROS tools must run on the system Python (a pyenv/conda python3 cannot see rospy).
export PATH="/usr/bin:/bin:$PATH"
mkdir -p "$build"
# shellcheck source=dev/lib.sh
. "$repo/dev/lib.sh"

# --- 1. ROS ------------------------------------------------------------------------------
ROS_SETUPS="/opt/ros/noetic/setup.bash /opt/ros/one/setup.bash"
# What we use, by Debian's names; /opt/ros distributions name them ros-DISTRO-*.
DEBIAN_PKGS="python3-rospy python3-rostopic python3-roslaunch python3-rosbag python3-rosmsg
  python3-rosnode python3-rosmaster python3-rosparam python3-rosservice python3-rosunit rosbash
  catkin ros-message-generation ros-message-runtime python3-std-msgs ros-std-msgs libstd-msgs-dev
  python3-serial python3-ruamel.yaml python3-numpy python3-scipy python3-matplotlib python3-venv
  python3-pip python3-geometry-msgs python3-nav-msgs
  python3-sensor-msgs python3-diagnostic-msgs python3-tf2-msgs
  python3-std-srvs tmux ros-robot-state-publisher liburdfdom-tools"
# For view.launch and its headless check (tests skip the RViz check without them).
DEBIAN_VIEW_PKGS="rviz xvfb"
# A real browser for the commissioning report's tests, and the figures' font (tests skip
# the browser checks where apt has no chromium: Ubuntu ships it as a snap).
BROWSER_PKGS="chromium fonts-dejavu-core"
OPT_ROS_PKGS="rospy rostopic roslaunch rosbag rosmsg rosnode rosunit rosbash catkin
  message-generation message-runtime std-msgs geometry-msgs nav-msgs sensor-msgs std-srvs diagnostic-msgs
  tf2-msgs robot-state-publisher rviz"
OPT_SYSTEM_PKGS="python3-serial python3-ruamel.yaml python3-numpy python3-scipy python3-matplotlib
  python3-venv python3-pip tmux liburdfdom-tools xvfb"

missing_pkgs() { local p; for p in "$@"; do installed "$p" || echo "$p"; done; }
installable() {
  local policy
  policy=$(apt-cache policy "$1" 2>/dev/null)
  [[ $policy == *"Candidate: "* && $policy != *"Candidate: (none)"* ]]
}

apt_install() {
  say "installing $*"
  export DEBIAN_FRONTEND=noninteractive
  { as_root apt-get update -qq && as_root apt-get install -y -qq "$@"; } >"$build/apt.log" 2>&1 \
    || { tail -20 "$build/apt.log" >&2; die "apt-get failed (log: build/apt.log)"; }
}

ros_setup=""
for f in $ROS_SETUPS; do [ -f "$f" ] && { ros_setup=$f; break; }; done
if [ -n "$ros_setup" ]; then
  distro=$(basename "$(dirname "$ros_setup")")
  pkgs="$OPT_SYSTEM_PKGS"
  for p in $OPT_ROS_PKGS; do pkgs="$pkgs ros-$distro-$p"; done
elif command -v apt-get >/dev/null; then
  pkgs="$DEBIAN_PKGS"
  if ! installed python3-rospy && ! installable python3-rospy; then
    # a fresh system may have no package lists yet: read them once before deciding
    as_root apt-get update -qq >"$build/apt.log" 2>&1 || true
  fi
  installed python3-rospy || installable python3-rospy || die "no ROS 1 found: looked for" \
    "$ROS_SETUPS and for Debian's ROS 1 packages (python3-rospy, catkin) in apt; install ROS" \
    "Noetic (Ubuntu 20.04) or ROS-O, or use Debian 12/13 or Ubuntu 22.04/24.04"
else
  die "no ROS 1 found: looked for $ROS_SETUPS and for apt (Debian's ROS 1 packages);" \
    "install ROS Noetic or ROS-O, or use a Debian/Ubuntu system"
fi
if [ -z "$ros_setup" ]; then
  for p in $DEBIAN_VIEW_PKGS; do installable "$p" && pkgs="$pkgs $p"; done
fi
for p in $BROWSER_PKGS; do installed "$p" || ! installable "$p" || pkgs="$pkgs $p"; done
# shellcheck disable=SC2086
need=$(missing_pkgs $pkgs | tr '\n' ' ')
# shellcheck disable=SC2086
[ -n "${need// /}" ] && apt_install $need
if [ -n "$ros_setup" ]; then
  set +u   # ROS's setup scripts read unset variables
  # shellcheck disable=SC1090
  source "$ros_setup"
  set -u
fi

# --- 2. test venv ------------------------------------------------------------------------
# The venv sees the system's packages, and pip only adds what the system lacks: whatever
# the system holds of the compiled stack (numpy and what is built against it) is pinned
# (build/system-stack.txt), so pip never puts a second numpy in front of the system's
# matplotlib or scipy. When that set changes (rosdep installs Debian's matplotlib after
# a first `make test`, say), the venv is made anew from it.
stamp="$venv/.requirements.stamp"
pins="$build/system-stack.txt"
"$python" "$repo/dev/system_stack.py" >"$pins.new" \
  || die "cannot read the Python packages of $python (see above)"
own_venv=$(cd "$(dirname "$python")/.." && pwd)   # the py38 leg's venv is its python's
if [ -x "$venv/bin/python" ] && ! cmp -s "$pins.new" "$venv/.system-stack.txt" 2>/dev/null \
    && [ "$(cd "$venv" && pwd)" != "$own_venv" ]; then
  say "the system's numpy, scipy or matplotlib changed: making the test venv anew"
  rm -rf "$venv"
fi
mv "$pins.new" "$pins"
if [ ! -x "$venv/bin/python" ]; then
  say "creating the test venv in ${venv#"$repo"/}"
  "$python" -m venv --system-site-packages "$venv" >"$build/venv.log" 2>&1 \
    || { cat "$build/venv.log" >&2; die "cannot create the venv with $python"; }
fi
if [ ! -f "$stamp" ] || [ "$req" -nt "$stamp" ] || ! cmp -s "$pins" "$venv/.system-stack.txt"; then
  say "installing test packages ($(grep -v '^#' "$req" | tr '\n' ' '))"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -c "$pins" -r "$req" \
    >"$build/pip.log" 2>&1 || { tail -20 "$build/pip.log" >&2; die "pip install failed" \
      "(log: build/pip.log; the system's packages it had to keep: build/system-stack.txt)"; }
  cp "$pins" "$venv/.system-stack.txt"
  touch "$stamp"
fi
"$venv/bin/python" "$repo/dev/system_stack.py" --check \
  || die "the test venv's packages do not load together (above); 'make clean setup' makes it anew"
# The coverage-guided fuzzer is optional: where no wheel exists, fuzz_parser.py uses hypothesis.
if [ ! -f "$venv/.atheris.stamp" ]; then
  "$venv/bin/python" -m pip install -q --disable-pip-version-check atheris >"$build/atheris.log" 2>&1 \
    || say "atheris does not install here: the fuzzer falls back to hypothesis"
  touch "$venv/.atheris.stamp"
fi

# --- 3. private catkin workspace -----------------------------------------------------------
link_package "$repo" "$ws"
if ! (cd "$ws" && catkin_make -DPYTHON_EXECUTABLE="$python" -DCMAKE_BUILD_TYPE=Release) \
    >"$build/catkin.log" 2>&1; then
  tail -30 "$build/catkin.log" >&2
  die "catkin_make failed (log: build/catkin.log)"
fi
