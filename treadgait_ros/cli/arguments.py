"""Options several subcommands share: the gait problem's inputs."""
from __future__ import annotations

from pathlib import Path


EDITS_HELP = ("model edits YAML (muscle strength, mass, tendons, contact stiffness and dissipation); repeat to "
              "apply several in order (factors multiply)")


def add_gait_inputs(p) -> None:
    """--intervals, --model, --edits and --config of a subcommand that predicts gait."""
    p.add_argument("--intervals", type=int, default=None, help="mesh intervals (default config/gait.yaml)")
    p.add_argument("--model", type=Path, default=None, help="OpenSim model (default: bundled 2D_gait.osim)")
    p.add_argument("--edits", type=Path, action="append", default=None, help=EDITS_HELP)
    p.add_argument("--config", type=Path, action="append", default=None,
                   help="settings YAML laid over config/gait.yaml (only what it changes); repeat to lay "
                        "several in order, the last on top")


def add_result_outputs(p, json_help: str = "print one JSON object of measures on stdout") -> None:
    """--out (a folder, created) and --json of a subcommand that writes result files."""
    p.add_argument("--out", required=True, type=Path, help="output folder (created)")
    p.add_argument("--json", action="store_true", help=json_help)
