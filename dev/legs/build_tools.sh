# `make test-build-tools`: every catkin build tool, and everything users run from an
# install space alone. Run with bash; needs `make setup` (ROS, the test venv) first.
#   catkin_make (devel, run_tests, install), catkin build (devel,
#   --install, catkin test), catkin_make_isolated --install, catkin_lint -W2.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
leg="$repo/build/tools"
tools="$leg/venv"
export PATH="/usr/bin:/bin:$PATH"
# shellcheck source=dev/lib.sh
. "$repo/dev/lib.sh"

say() { echo "test-build-tools: $*"; }
fail() { echo "test-build-tools: FAILED: $*" >&2; exit 1; }
[ -x "$repo/.venv/bin/python" ] || fail "the test venv is missing: run make setup first"
command -v catkin_make >/dev/null || fail "catkin_make is missing: run make setup first"
if [ ! -x "$tools/bin/catkin" ] || [ ! -x "$tools/bin/catkin_lint" ]; then
  say "installing catkin-tools and catkin-lint in build/tools/venv"
  mkdir -p "$leg"
  /usr/bin/python3 -m venv --system-site-packages "$tools"
  "$tools/bin/python" -m pip install -q --disable-pip-version-check catkin-tools catkin-lint \
    >"$leg/pip.log" 2>&1 || { tail -5 "$leg/pip.log" >&2; fail "pip could not install them"; }
fi

fresh_ws() {   # fresh_ws NAME: a new workspace with the package linked in
  rm -rf "${leg:?}/$1"
  mkdir -p "$leg/$1/src"
  link_package "$repo" "$leg/$1"
  echo "$leg/$1"
}

free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

# check_space SETUP [demo]: what a user runs, from that space alone (cwd outside the clone)
check_space() {
  local setup=$1 share port log
  (
    set +u; . "$setup"; set -u
    cd /tmp
    share=$(rospack find MCtrlNode)
    case "$share" in
      "$(dirname "$setup")"/*) ;;
      *) fail "$setup finds the package outside the install space: $share" ;;
    esac
    for f in udev/99-mctrl.rules config/mctrl.yaml launch/sim.launch launch/mctrl.launch \
             launch/Controller-test.launch launch/view.launch urdf/fourdriver.urdf \
             rviz/mctrl.rviz docs/protocol.md; do
      [ -f "$share/$f" ] || fail "$share/$f is not installed"
    done
    # (output captured first: with pipefail, `cmd | grep -q` fails when grep leaves early)
    [[ $(rosrun MCtrlNode MCtrlNode --help) == *"usage: rosrun MCtrlNode MCtrlNode"* ]] \
      || fail "rosrun MCtrlNode MCtrlNode --help"
    [ "$(rosrun MCtrlNode mctrl-tool encode --rpm 100 100)" = \
      "66 AA 0B 03 05 00 64 00 64 00 00 00 00 EB" ] || fail "rosrun MCtrlNode mctrl-tool"
    [[ $(rosrun MCtrlNode mctrl-sim --help) == *"usage: mctrl-sim"* ]] || fail "mctrl-sim --help"
    port=$(free_port)
    log=$(mktemp)
    ROS_MASTER_URI="http://127.0.0.1:$port/" ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 \
      ROS_HOME=$(mktemp -d) setsid roslaunch -p "$port" MCtrlNode sim.launch \
      link:="$(mktemp -u /tmp/mctrl-leg-XXXXXX)" >"$log" 2>&1 &
    local pid=$!
    local i
    for i in $(seq 1 100); do grep -q "keepalive" "$log" && break; sleep 0.2; done
    kill -INT -- "-$pid" 2>/dev/null || true
    wait "$pid" || true
    grep -q "keepalive" "$log" || { tail -20 "$log" >&2; fail "roslaunch MCtrlNode sim.launch"; }
    # its robot_description came from the installed mctrl-tool (roslaunch ran it)
    grep -q "process\[robot_state_publisher" "$log" \
      || { tail -20 "$log" >&2; fail "sim.launch did not start robot_state_publisher"; }
    if [ "${2:-}" = demo ]; then
      python3 -m mctrl_node.ros_io.demo >"$log" 2>&1 || { tail -20 "$log" >&2; fail "the demo"; }
      grep -q "last frame on the wire: .* (stop)" "$log" || fail "the demo did not end on a stop"
    fi
  )
  say "ok: $setup"
}

failed_tests() {   # failed_tests XML: each failing test and the last lines of its message
  /usr/bin/python3 - "$1" <<'PY'
import sys
import xml.etree.ElementTree as ET
for case in ET.parse(sys.argv[1]).getroot().iter("testcase"):
    for bad in list(case.findall("failure")) + list(case.findall("error")):
        print("failed: %s::%s" % (case.get("classname"), case.get("name")))
        for line in (bad.text or bad.get("message") or "").splitlines()[-15:]:
            print("    " + line)
PY
}

build() {   # build LOG CMD...: run a build quietly, its log kept
  local log=$1; shift
  "$@" >"$log" 2>&1 || { tail -30 "$log" >&2; fail "$*"; }
}

say "catkin_lint -W2"
lint=$(fresh_ws lint)
out=$(cd "$lint" && "$tools/bin/catkin_lint" -W2 -q --offline src 2>&1 |
      grep -v 'Package name "MCtrlNode" does not follow the naming conventions' |
      grep -v "rosdep database\|unknown dependencies will be ignored" || true)
[ -z "$out" ] || fail "catkin_lint -W2 says: $out"

# run_tests runs the command-line and node tests from that devel space (rosrun finds the
# node there); the whole suite is make test's, on the same machine and venv.
RUN_TESTS="test_cli or test_node"
say "catkin_make, run_tests ($RUN_TESTS), install"
ws=$(fresh_ws catkin_make)
build "$leg/catkin_make.log" bash -c "cd '$ws' && catkin_make -DPYTHON_EXECUTABLE='$repo/.venv/bin/python'"
(cd "$ws" && set +u && . devel/setup.bash && set -u &&
 PYTEST_ADDOPTS="-n ${TEST_JOBS:-2} -k '$RUN_TESTS'" catkin_make run_tests \
   -DPYTHON_EXECUTABLE="$repo/.venv/bin/python" >"$leg/run_tests.log" 2>&1) || true
xml="$ws/build/test_results/MCtrlNode/pytest-mctrl.xml"
[ -f "$xml" ] || { tail -30 "$leg/run_tests.log" >&2; fail "run_tests left no $xml"; }
if ! (cd "$ws" && catkin_test_results build/test_results); then
  failed_tests "$xml" >&2
  fail "run_tests: failures (log: $leg/run_tests.log)"
fi
tests=$(grep -o 'tests="[0-9]*"' "$xml" | head -1 | tr -dc 0-9)
[ "${tests:-0}" -ge 30 ] || fail "run_tests ran ${tests:-0} tests, not those of $RUN_TESTS"
say "run_tests ran $tests tests, JUnit XML in $xml"
build "$leg/catkin_make_install.log" bash -c "cd '$ws' && catkin_make install"
check_space "$ws/install/setup.bash" demo

say "catkin build (devel and --install), catkin test"
ws=$(fresh_ws catkin_tools)
# (the test venv's python, which has pytest, as for run_tests above)
build "$leg/catkin_build.log" bash -c "cd '$ws' && '$tools/bin/catkin' init &&
  '$tools/bin/catkin' config --cmake-args -DPYTHON_EXECUTABLE='$repo/.venv/bin/python' &&
  '$tools/bin/catkin' build --no-status"
ws_install=$(fresh_ws catkin_tools_install)
build "$leg/catkin_build_install.log" bash -c "cd '$ws_install' && '$tools/bin/catkin' init &&
  '$tools/bin/catkin' config --install && '$tools/bin/catkin' build --no-status"
check_space "$ws_install/install/setup.bash"
(cd "$ws" && PYTEST_ADDOPTS="-k test_layout" "$tools/bin/catkin" test --no-status MCtrlNode \
  >"$leg/catkin_test.log" 2>&1) || { tail -20 "$leg/catkin_test.log" >&2; fail "catkin test"; }
[ -n "$(find "$ws" -name pytest-mctrl.xml)" ] || fail "catkin test left no JUnit XML"

say "catkin_make_isolated --install"
ws=$(fresh_ws isolated)
build "$leg/isolated.log" bash -c "cd '$ws' && catkin_make_isolated --install"
check_space "$ws/install_isolated/setup.bash"
say "all build tools pass"
