#!/usr/bin/env bash
# `make test-py38`: the runtime and its suite on Noetic's Python 3.8, with Debian's
# ros_comm Python packages. This is Noetic's interpreter with Debian's ROS, not an
# Ubuntu 20.04 machine: pyenv's 3.8, a venv with pip's copies of the compiled or
# version-bound packages, a .pth to the system's (pure Python) ROS 1 packages (the node
# needs none of the compiled ones, such as tf2_py), and a workspace built with
# -DPYTHON_EXECUTABLE set to the venv's python, so `rosrun` starts the node on 3.8 (the suite checks that it did).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
leg="$repo/build/py38"
venv="$leg/venv"
SYSTEM_ROS=/usr/lib/python3/dist-packages

fail() { echo "test-py38: $*" >&2; exit 1; }
py=""
for candidate in ${MCTRL_PY38:-} "$HOME"/.pyenv/versions/3.8.*/bin/python3.8 /usr/bin/python3.8; do
  [ -x "$candidate" ] && py=$candidate
done
[ -n "$py" ] || fail "no Python 3.8 found (looked in ~/.pyenv/versions/3.8.*/bin and" \
  "/usr/bin; pyenv install 3.8, or set MCTRL_PY38=/path/to/python3.8)"
bash "$repo/dev/setup.sh"          # the system's ROS 1 packages, as make test has them
[ -d "$SYSTEM_ROS/rospy" ] || fail "rospy is not in $SYSTEM_ROS: this leg needs Debian's" \
  "ROS 1 packages"

mkdir -p "$leg"
if [ ! -x "$venv/bin/python" ]; then
  echo "test-py38: creating a venv of $py in build/py38/venv"
  "$py" -m venv "$venv"
fi
site=$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
req="$repo/test/requirements-py38.txt"
if [ ! -f "$venv/.requirements.stamp" ] || [ "$req" -nt "$venv/.requirements.stamp" ]; then
  # before the .pth below: pip must not take Debian's 3.11 builds as installed
  rm -f "$site/system-ros1.pth"
  echo "test-py38: installing $(grep -v '^#' "$req" | tr '\n' ' ')"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req" \
    >"$leg/pip.log" 2>&1 || { tail -20 "$leg/pip.log" >&2; fail "pip install failed"; }
  touch "$venv/.requirements.stamp"
fi
echo "$SYSTEM_ROS" >"$site/system-ros1.pth"     # after the venv's own: pip's copies win

MCTRL_PYTHON="$venv/bin/python" MCTRL_VENV="$venv" MCTRL_WS="$leg/ws" \
  MCTRL_REQUIREMENTS="$req" bash "$repo/dev/setup.sh"
echo "test-py38: $("$venv/bin/python" --version), the suite and the node on it"
cd "$repo"
MCTRL_WS="$leg/ws" MCTRL_EXPECT_PYTHON=3.8 MCTRL_LEG=py38 bash "$repo/dev/rosenv" \
  "$venv/bin/python" -m pytest test -p no:cacheprovider -n "${TEST_JOBS:-2}"
