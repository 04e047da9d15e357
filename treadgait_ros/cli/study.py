"""`treadgait study`: the whole paper in one command, with a report beside the paper's numbers."""
from __future__ import annotations

from pathlib import Path

from treadgait_ros.cli.outputs import output_dir
from treadgait_ros.cli.progress import print_progress
from treadgait_ros.models import load_model
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.block_motions import load_block_study
from treadgait_ros.reports.study_report import write_study
from treadgait_ros.settings import layered_parameters
from treadgait_ros.studies.paper_study import run_study
from treadgait_ros.studies.study_settings import load_study_settings


def add_parser(subparsers) -> None:
    """Register `study`."""
    p = subparsers.add_parser("study", help="block, tracking, three belt speeds, overground, report",
                              description=__doc__)
    p.add_argument("--out", required=True, type=Path, help="output folder (created)")
    p.add_argument("--intervals", type=int, default=None, help="gait mesh intervals (default the study's gait settings')")
    p.add_argument("--config", type=Path, action="append", default=None,
                   help="study settings YAML laid over config/study.yaml (belt speeds, gait_config, step-time bounds; only what it "
                        "changes); repeat to lay several in order")
    p.set_defaults(func=run)


def run(args) -> int:
    """Run the study and write report.md; exit 1 when any solve did not converge."""
    study = load_study_settings(layered_parameters(args.config, "study.yaml", "treadgait_study"))
    service = GaitService(study.gait_settings(args.intervals))
    block_study = load_block_study()
    out = output_dir(args.out)
    block_model = load_model(block_study.model_file)
    result = run_study(block_model, block_study, service, study, print_progress("study"))
    report = write_study(block_model, service.model, service.settings, result, out)
    print(f"report: {report}")
    runs = [m.measures for m in result.block.values()] + [r.measures for r in result.treadmill.values()]
    runs += [result.overground.measures, result.overground_from_treadmill.measures,
             result.treadmill_from_overground.measures]
    return 0 if all(m["converged"] for m in runs) else 1
