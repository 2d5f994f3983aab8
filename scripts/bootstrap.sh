#!/usr/bin/env bash
# Idempotent set-up of the workspace: .venv (Python 3.11) with the pinned packages from
# requirements.lock, then `colcon build --symlink-install`. Both README commands call it.
# Work already done is skipped: the venv is keyed on the lock file, the build on the package
# manifests, so a second run takes a few seconds.
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
venv="$root/.venv"
say() { echo "[bootstrap] $*" >&2; }

find_python() {
  for cand in "${PYTHON:-}" python3.11 /usr/bin/python3.11 /usr/local/bin/python3.11 python3; do
    [ -n "$cand" ] || continue
    if command -v "$cand" >/dev/null 2>&1 &&
       "$cand" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null; then
      command -v "$cand"; return 0
    fi
  done
  return 1
}

stamp_of() { cat "$@" 2>/dev/null | sha256sum | cut -c1-16; }

lock_stamp="$(stamp_of requirements.lock scripts/bootstrap.sh)"
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/.lock-stamp" 2>/dev/null)" != "$lock_stamp" ]; then
  py="$(find_python)" || {
    say "Python 3.11 not found; installing it from Debian's packages"
    if command -v apt-get >/dev/null 2>&1; then
      (apt-get update -qq && apt-get install -y -qq python3.11 python3.11-venv) >&2
    fi
    py="$(find_python)" || { echo "bootstrap: Python 3.11 is required and could not be found or installed" >&2; exit 2; }
  }
  say "creating $venv with $py"
  [ -x "$venv/bin/python" ] || "$py" -m venv "$venv"
  pip_log="$root/log-pip-install.txt"
  { "$venv/bin/python" -m pip install -q --disable-pip-version-check \
      'pip==26.3' 'setuptools==79.0.1' 'wheel==0.48.0' &&
    "$venv/bin/python" -m pip install -q --disable-pip-version-check -r requirements.lock
  } >"$pip_log" 2>&1 || {
    grep -v 'is ignored: it is neither a file nor a directory' "$pip_log" >&2
    echo "bootstrap: installing requirements.lock failed (full log: $pip_log)" >&2; exit 2; }
  echo "$lock_stamp" > "$venv/.lock-stamp"
fi

# colcon build: only when a package manifest, setup file or entry point changed.
build_stamp="$(stamp_of src/*/package.xml src/*/setup.py src/*/setup.cfg colcon.meta)"
if [ ! -d "$root/install" ] || [ "$(cat "$root/install/.build-stamp" 2>/dev/null)" != "$build_stamp" ]; then
  say "colcon build --symlink-install"
  (
    # shellcheck disable=SC1091
    source "$venv/bin/activate"
    colcon --log-base "$root/log" build --symlink-install --base-paths src \
      --build-base "$root/build" --install-base "$root/install" >"$root/log-colcon-build.txt" 2>&1 ||
      { cat "$root/log-colcon-build.txt" >&2; echo "bootstrap: colcon build failed (log above)" >&2; exit 2; }
  )
  # Make the packages importable and their executables callable from the venv without
  # sourcing install/setup.bash: one .pth line per package source, one symlink per executable.
  site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
  : > "$site/ts_workspace.pth"
  # build/<pkg> holds the package (symlinked to src/) and its egg-info, which the console
  # scripts' entry-point lookup needs.
  for pkg in "$root"/src/*/; do
    [ -f "$pkg/package.xml" ] && echo "$root/build/$(basename "$pkg")" >> "$site/ts_workspace.pth"
  done
  for exe in "$root"/install/*/lib/*/*; do
    [ -f "$exe" ] && [ -x "$exe" ] && ln -sf "$exe" "$venv/bin/$(basename "$exe")"
  done
  echo "$build_stamp" > "$root/install/.build-stamp"
fi
