# Shared by dev/setup.sh, dev/ros2_setup.sh and the legs: sourced, not run. say and die
# name the script as $say_as says (default: setup).

say() { echo "${say_as:-setup}: $*" >&2; }
die() { echo "${say_as:-setup}: $*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else die "need root to run: $* (no sudo here)"; fi
}

# (no `cmd | grep -q` here: with pipefail, grep leaving early fails the pipeline)
installed() { [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null)" = "install ok installed" ]; }

# link_package REPO WS: make WS/src/MCtrlNode a real folder of links to the repository's
# entries (not a link to the repository itself, which holds build/: rosrun searches the
# package folder and would otherwise find the workspace again inside it, as a loop and a
# second copy), and WS/src/dgvmsg a link to the message package.
link_package() {
  local repo=$1 ws=$2 pkg="$2/src/MCtrlNode" entry name link
  mkdir -p "$pkg"
  ln -sfn "$repo/dgvmsg" "$ws/src/dgvmsg"
  for entry in "$repo"/* "$repo"/.[!.]*; do
    name=$(basename "$entry")
    case "$name" in build|dgvmsg|dev|.git|.venv|.ci|.pytest_cache|.hypothesis|'.[!.]*') continue ;; esac
    [ -e "$entry" ] && ln -sfn "$entry" "$pkg/$name"
  done
  for link in "$pkg"/*; do   # drop links to entries that were removed
    if [ -L "$link" ] && [ ! -e "$link" ]; then rm -f "$link"; fi
  done
}
