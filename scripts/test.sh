#!/usr/bin/env bash
# Sets everything up, then runs the test suite (benchmarks excluded) on TREADGAIT_TEST_WORKERS
# pytest-xdist workers (default 2, one per core of the CI machine; 0 runs in this process).
# Each test file stays on one worker, the longest first (test/conftest.py). Exit code: pytest's.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/ros_env.sh
export MPLBACKEND=Agg
# the workers already fill the cores: one evaluation thread each, unless asked otherwise
export TREADGAIT_THREADS=${TREADGAIT_THREADS:-1}
exec .venv/bin/python -m pytest test -n "${TREADGAIT_TEST_WORKERS:-2}" --dist loadfile --no-loadscope-reorder "$@"
