# What `make bench` adds to `make setup`, where it can: roscpp headers, g++ and pkg-config
# for the C++ twin (bench/roscpp_floor.cpp), py-spy for the node's thread names. Without them the
# bench says so in one line and goes on. Run with bash.
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
say() { echo "bench-setup: $*" >&2; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else return 1; fi; }
need=""
for p in libroscpp-dev g++ pkg-config; do
  [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = "install ok installed" ] || need="$need $p"
done
if [ -n "$need" ] && command -v apt-get >/dev/null; then
  say "installing$need (for the C++ twin)"
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq $need >"$repo/build/bench-apt.log" 2>&1 \
    || say "could not install$need: the bench runs without the C++ twin"
fi
if [ ! -x "$repo/.venv/bin/py-spy" ]; then
  "$repo/.venv/bin/python" -m pip install -q --disable-pip-version-check py-spy \
    >"$repo/build/bench-pip.log" 2>&1 || say "py-spy does not install: threads are shown by id"
fi
exit 0
