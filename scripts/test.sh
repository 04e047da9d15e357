#!/usr/bin/env bash
# Sets everything up, then runs the test suite (benchmarks excluded). Exit code: pytest's.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/ros_env.sh
export MPLBACKEND=Agg
exec .venv/bin/python -m pytest test "$@"
