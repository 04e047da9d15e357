"""`treadgait sweep`: a grid of predictions (speeds x surfaces x model edits) as Ray tasks."""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from treadgait_ros.cli.outputs import output_dir
from treadgait_ros.errors import InputError
from treadgait_ros.plotting.sweep_figure import sweep_figure
from treadgait_ros.sweeps.case_store import CaseStore
from treadgait_ros.sweeps.ray_runner import run_sweep
from treadgait_ros.sweeps.results_table import CSV, PARQUET, read_table, write_table
from treadgait_ros.sweeps.sweep_config import load_sweep

FIGURE = "summary.png"


def add_parser(subparsers) -> None:
    """Register `sweep`."""
    p = subparsers.add_parser("sweep", help="a grid of predictions on Ray (local or a cluster), resumable",
                              description=__doc__)
    p.add_argument("--config", required=True, type=Path, help="sweep YAML (e.g. config/sweeps/plantarflexor_weakness.yaml)")
    p.add_argument("--out", required=True, type=Path, help="output folder (created; a rerun resumes it)")
    p.add_argument("--address", default=None,
                   help="a running Ray cluster (ray start --head ...; e.g. 127.0.0.1:6379); default: local Ray")
    p.add_argument("--workers", type=int, default=None,
                   help="cases solved at once (default: every core here, or the cluster's CPUs)")
    p.add_argument("--json", action="store_true", help="print one JSON summary on stdout")
    p.set_defaults(func=run)


def run(args) -> int:
    """Check the whole grid, solve what is not finished, write table and figure; exit 1 when a
    case failed."""
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers must be a positive integer, got {args.workers}")
    plan = load_sweep(args.config)
    out = output_dir(args.out)
    store = CaseStore(out, plan)
    workers = args.workers
    if workers is None and args.address is None:
        workers = os.cpu_count() or 1
    outcome = run_sweep(store, workers, args.address)
    records = [r for r in (store.record(c) for c in plan.cases) if r is not None]
    write_table(out, records)
    figure = sweep_figure(read_table(out / PARQUET), out / FIGURE, title=f"Sweep {args.config.stem}")
    failed = [r for r in records if r["status"] != "finished"]
    summary = {"cases": len(plan.cases), "solved": len(outcome.solved), "skipped": len(outcome.skipped),
               "failed": len(failed), "retried": len(outcome.retried), "wall_s": round(outcome.wall_s, 3),
               "table": str(out / PARQUET), "csv": str(out / CSV), "figure": str(figure),
               "failures": {r["case"]: r["reason"] for r in failed}}
    if not outcome.solved and not outcome.failed:
        message = f"solved nothing: all {len(plan.cases)} cases were already finished in {out}"
    else:
        message = (f"solved {len(outcome.solved)} of {len(plan.cases)} cases in {outcome.wall_s:.1f} s "
                   f"({len(outcome.skipped)} finished before, {len(failed)} failed, {len(outcome.retried)} retried)")
    print(message, file=sys.stderr if args.json else sys.stdout)
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"table: {out / PARQUET} ({out / CSV}); figure: {figure}")
    return 1 if failed else 0
