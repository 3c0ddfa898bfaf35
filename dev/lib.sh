# Shared by dev/setup.sh and the legs: sourced, not run.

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
