#!/usr/bin/env bash
# Set up a local virtual environment (if needed) and reproduce the paper end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/_venv.sh
ensure_venv
exec "$VENV/bin/fuzzysmc" reproduce "$@"
