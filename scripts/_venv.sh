# Sourced by the scripts: creates .venv on first use and installs the package with the given extras,
# every dependency (and pip, and the build back-end) at the version pinned in requirements/ci.txt, so a
# commit sets up the same environment on any later day (refresh: bash scripts/lock.sh).
VENV="${FUZZYSMC_VENV:-.venv}"
LOCK="$PWD/requirements/ci.txt"
# What an editable install depends on, as one hash: the build files and the lock, the list of the
# package's files (the editable install maps the files it saw at install time: a file added, moved or
# removed since needs a reinstall) and the contents of the C sources (compiled at install time). The
# Python files' contents are not in it: an editable install reads them live.
install_fingerprint() {
  {
    cat pyproject.toml "$LOCK" CMakeLists.txt 2>/dev/null
    find src -name __pycache__ -prune -o -type f ! -name '*.pyc' -print 2>/dev/null | LC_ALL=C sort
    find runtime src \( -path 'runtime/build*' -o -name __pycache__ \) -prune -o -type f \
      \( -name '*.[ch]' -o -name CMakeLists.txt -o -name '*.cmake' -o -name '*.cmake.in' \) -print 2>/dev/null \
      | LC_ALL=C sort | while IFS= read -r f; do printf '%s\n' "$f"; cat "$f"; done
  } | sha256sum | cut -d' ' -f1
}

ensure_venv() {
  local extras="${1:-}"
  local stamp="$VENV/.fuzzysmc-installed-${extras:-base}"
  if [ ! -x "$VENV/bin/python" ]; then
    echo "== creating the virtual environment $VENV"
    python3 -m venv "$VENV"
  fi
  local fingerprint
  fingerprint="$(install_fingerprint)"
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$fingerprint" ]; then
    local what="fuzzysmc"
    [ -n "$extras" ] && what="fuzzysmc[$extras]"
    echo "== installing $what into $VENV: its dependencies from the package index, and the C"
    echo "   runtime compiled with CMake (a minute or two the first time; quick when up to date)"
    # PIP_CONSTRAINT (not -c) so that the isolated build environment is pinned too
    "$VENV/bin/python" -m pip install --disable-pip-version-check -q -c "$LOCK" pip
    if [ -n "$extras" ]; then
      PIP_CONSTRAINT="$LOCK" "$VENV/bin/python" -m pip install --disable-pip-version-check -q -e ".[${extras}]"
    else
      PIP_CONSTRAINT="$LOCK" "$VENV/bin/python" -m pip install --disable-pip-version-check -q -e .
    fi
    printf '%s\n' "$fingerprint" > "$stamp"
    echo "== installed $what into $VENV"
  fi
}

# fuzzylite 6.0 (Debian package `fuzzylite`, GPL): the independent oracle of the fuzzy-system file
# formats, a test tool only. Installed when missing, in CI or when running as root; in CI a
# missing fuzzylite is an error (the tests fail rather than skip).
ensure_fuzzylite() {
  command -v fuzzylite >/dev/null 2>&1 && return 0
  local sudo=""
  if [ "$(id -u)" != 0 ] && [ "${CI:-}" = true ] && command -v sudo >/dev/null 2>&1; then
    sudo="sudo"
  fi
  if command -v apt-get >/dev/null 2>&1 && { [ "$(id -u)" = 0 ] || [ -n "$sudo" ]; }; then
    echo "== installing fuzzylite (test oracle of the FLL/.fis/FCL formats)"
    $sudo apt-get update -qq >/dev/null && $sudo apt-get install -y -qq fuzzylite >/dev/null || true
  fi
  if ! command -v fuzzylite >/dev/null 2>&1; then
    if [ "${CI:-}" = true ]; then
      echo "error: fuzzylite could not be installed; CI needs it (apt-get install fuzzylite)" >&2
      return 1
    fi
    echo "note: fuzzylite is not installed: its oracle tests will be skipped" >&2
  fi
}
