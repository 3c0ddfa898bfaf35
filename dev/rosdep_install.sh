#!/usr/bin/env bash
# Install every key of package.xml and dgvmsg/package.xml (ROS 1: ROS_VERSION=1) from
# Debian, as `rosdep install --from-paths . --ignore-src -y` does: Debian's own rosdep
# (python3-rosdep2) and its map of the ROS packages, with dev/rosdep/system.yaml for the
# system keys in place of rosdistro's files, which this needs no network for. Its state
# stays in build/rosdep (ROS_HOME, the sources list): the machine's own rosdep set-up is
# not touched. The CI legs run it before the README's commands, as a user with a ROS
# desktop has these packages. Needs root (or sudo) and apt.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
top="$repo/build/rosdep"
say_as=rosdep
# shellcheck source=dev/lib.sh
. "$repo/dev/lib.sh"
export PATH="/usr/bin:/bin:$PATH"
command -v apt-get >/dev/null || die "needs apt (Debian's packages)"
mkdir -p "$top/sources.list.d"
export DEBIAN_FRONTEND=noninteractive
if ! installed python3-rosdep2; then
  say "installing python3-rosdep2 (Debian's rosdep)"
  { as_root apt-get update -qq && as_root apt-get install -y -qq python3-rosdep2; } \
    >"$top/apt.log" 2>&1 || { tail -20 "$top/apt.log" >&2; die "apt-get failed (log: build/rosdep/apt.log)"; }
fi
debian_map=/usr/share/python3-rosdep2/debian.yaml
[ -f "$debian_map" ] || die "$debian_map is missing: python3-rosdep2 is not Debian's"
printf 'yaml file://%s debian\nyaml file://%s\n' "$debian_map" "$repo/dev/rosdep/system.yaml" \
  >"$top/sources.list.d/10-mctrl.list"
printf '%%YAML 1.1\n---\ntype: index\nversion: 4\ndistributions: {}\n' >"$top/index.yaml"
export ROSDEP_SOURCE_PATH="$top/sources.list.d" ROSDISTRO_INDEX_URL="file://$top/index.yaml"
export ROS_HOME="$top/home" ROS_VERSION=1 ROS_PYTHON_VERSION=3
rosdep update >"$top/update.log" 2>&1 || { cat "$top/update.log" >&2; die "rosdep update failed"; }
root_opt=()
[ "$(id -u)" -eq 0 ] && root_opt=(--as-root apt:false)
say "rosdep install --from-paths package.xml's folders --ignore-src -y"
# apt's own update first: rosdep only installs
as_root apt-get update -qq >"$top/apt.log" 2>&1 || true
rosdep install --from-paths "$repo" "$repo/dgvmsg" --ignore-src -y --rosdistro debian "${root_opt[@]}" \
  >"$top/install.log" 2>&1 || { grep -v "^WARNING: Package name" "$top/install.log" | tail -20 >&2;
    die "rosdep install failed (log: build/rosdep/install.log)"; }
say "every key is installed: $(grep -c . <(ROS_HOME="$top/home" rosdep keys --from-paths "$repo" "$repo/dgvmsg" \
  --ignore-src 2>/dev/null)) keys"
