#!/usr/bin/env bash
# `make lint`: ruff (pycodestyle, pyflakes, isort, bugbear: ruff.toml) and mypy (mypy.ini)
# over mctrl_node/, bench/, test/ and dev/, from a venv of their own in build/lint/venv with
# the versions of dev/lint-requirements.txt. No ROS is needed: ROS modules are Any.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
say_as="lint"
# shellcheck source=dev/lib.sh
. "$repo/dev/lib.sh"
venv="$repo/build/lint/venv"
req="$repo/dev/lint-requirements.txt"
stamp="$venv/.mctrl-lint.stamp"
cd "$repo"
if [ ! -f "$stamp" ] || [ "$req" -nt "$stamp" ]; then
  python=$(command -v python3 || true)
  [ -n "$python" ] || die "no python3 on PATH"
  if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv" 2>/dev/null || { rm -rf "$venv"; /usr/bin/python3 -m venv "$venv"; } \
      || die "cannot make a venv (install python3-venv)"
  fi
  say "installing $(grep -v '^#' "$req" | tr '\n' ' ')"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req" \
    >"$repo/build/lint/pip.log" 2>&1 || { tail -20 "$repo/build/lint/pip.log" >&2; die "pip failed"; }
  touch "$stamp"
fi
status=0
"$venv/bin/ruff" check mctrl_node bench test dev || status=1
"$venv/bin/mypy" mctrl_node bench dev/system_stack.py || status=1
# The tests are modules of their own folders (pytest puts each on sys.path), so the two
# conftest.py are checked apart; and without strict Optional: a test that meets None
# where it expects a value fails at once, as an assert before each use would.
"$venv/bin/mypy" --no-strict-optional test --exclude '^test/(ros2|tools)/conftest\.py$' || status=1
"$venv/bin/mypy" --no-strict-optional test/ros2/conftest.py || status=1
"$venv/bin/mypy" --no-strict-optional test/tools/conftest.py || status=1
# Commit subjects (docs/development.md, "Commits"): 72 characters at most from 0feeb78
# on; "prefix: what it does", in the imperative, from the commit before the rule.
length_from=0feeb78 rule_from=8bcd212
if git -C "$repo" cat-file -e "$length_from^{commit}" 2>/dev/null; then
  long=$(git -C "$repo" log --format='%s' "$length_from..$rule_from" | awk 'length($0) > 72')
  [ -z "$long" ] || { echo "$long"; say "commit subjects over 72 characters (above)"; status=1; }
fi
if git -C "$repo" cat-file -e "$rule_from^{commit}" 2>/dev/null; then
  "$venv/bin/python" "$repo/dev/commit_subjects.py" "$rule_from" \
    || { say "commit subjects that break the rule (above)"; status=1; }
fi
if [ "$status" -eq 0 ]; then say "ruff, mypy, commit subjects: clean"; else die "fix what is listed above"; fi
