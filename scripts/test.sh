#!/usr/bin/env bash
# Set up a local virtual environment (if needed) and run the whole test suite:
# lint, format check, strict typing, the C runtime's variant matrix and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/_venv.sh
ensure_venv test
ensure_fuzzylite

echo "== ruff check";         "$VENV/bin/ruff" check src tests benchmarks examples scripts
echo "== ruff format --check"; "$VENV/bin/ruff" format --check src tests benchmarks examples scripts
echo "== mypy --strict src";  "$VENV/bin/mypy" --strict src
if [ -f runtime/scripts/test_matrix.sh ]; then
  echo "== C runtime: {float,double} x {-O0,-O2} + ASan/UBSan"
  bash runtime/scripts/test_matrix.sh "${FUZZYSMC_MATRIX_DIR:-build/matrix}"
fi
# pytest-xdist spreads the tests over the machine's cores (FUZZYSMC_TEST_WORKERS=0 runs them in this
# one process); --durations lists the ten slowest tests in every run.
echo "== pytest (workers: ${FUZZYSMC_TEST_WORKERS:-auto})"
"$VENV/bin/python" -m pytest -n "${FUZZYSMC_TEST_WORKERS:-auto}" --durations=10 "$@"
