# Sourced by the scripts: creates .venv on first use and installs the package with the given extras.
VENV="${FUZZYSMC_VENV:-.venv}"
ensure_venv() {
  local extras="${1:-}"
  local stamp="$VENV/.fuzzysmc-installed-${extras:-base}"
  if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
  fi
  if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ] || [ -n "$(find runtime -newer "$stamp" -name '*.[ch]' -o -newer "$stamp" -name CMakeLists.txt 2>/dev/null | head -1)" ]; then
    "$VENV/bin/python" -m pip install --disable-pip-version-check -q --upgrade pip
    if [ -n "$extras" ]; then
      "$VENV/bin/python" -m pip install --disable-pip-version-check -q -e ".[${extras}]"
    else
      "$VENV/bin/python" -m pip install --disable-pip-version-check -q -e .
    fi
    touch "$stamp"
  fi
}
