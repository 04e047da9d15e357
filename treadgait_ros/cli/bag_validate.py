"""`treadgait bag-validate BAG`: recompute the gait measures of every recorded GaitSolution offline.

From each /gait/solution message's stride (joint positions and velocities, OpenSim coordinates)
the GRFs, heels and COM are recomputed with the model's functions and the measures with
metrics.gait, then compared with the measures and GRFs the planner published. A value agrees when
|recomputed - published| <= atol + rtol |published| (in the measure's own unit: s, m, BW, deg,
m/s; N for GRFs). Exit 0 when everything agrees, 1 otherwise, 2 for bad input (no such bag, no
solutions, another model). Needs no ROS: the message types come from the bag's own schemas.
It also says, for each stage of the recorded belt-speed commands, whether its gait was published
before the stage ended (metrics/stage_timing; reported, not part of the exit code).
"""
from __future__ import annotations

import argparse
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from treadgait_ros.collocation import Solution
from treadgait_ros.errors import InputError
from treadgait_ros.metrics.gait import GAIT_MEASURES, gait_measures
from treadgait_ros.models import ModelEdits, load_model
from treadgait_ros.metrics.stage_timing import stage_timing
from treadgait_ros.nodes import BELT_SPEED_TOPIC, SOLUTION_TOPIC
from treadgait_ros.planning.cache import model_id
from treadgait_ros.problems.gait_prediction import stride_data, stride_outputs
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.gait_structure import gait_structure
from treadgait_ros.problems.naming import activation_path, speed_path, value_path
from treadgait_ros.recording.reader import BagReader
from treadgait_ros.settings import load_parameters
from treadgait_ros.visualization.frames import vector_to_ros

FEET = {"left": "l", "right": "r"}


@dataclass(frozen=True)
class RecordedGait:
    """One recorded GaitSolution recomputed: receive time [s since epoch], belt speed [m/s], stride,
    outputs (OpenSim ground), recomputed and published measures, and the worst GRF gap [N]."""

    log_time_s: float
    speed: float
    from_cache: bool
    stride: Solution
    outputs: dict
    measures: dict
    published: dict
    grf_gap_n: float
    strategy: dict


def add_parser(subparsers) -> None:
    """Register `bag-validate`."""
    p = subparsers.add_parser("bag-validate", help="recompute a bag's gait measures and compare",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bag", type=Path, help="bag folder (or a single .mcap file)")
    p.add_argument("--model", type=Path, default=None, help="OpenSim model the planner used (default: gait.yaml's)")
    p.add_argument("--edits", type=Path, default=None, help="model edits YAML the planner used")
    p.add_argument("--config", type=Path, default=None, help="gait settings YAML (grf_threshold; default config/gait.yaml)")
    p.add_argument("--rtol", type=float, default=1e-6, help="relative tolerance (default 1e-6)")
    p.add_argument("--atol", type=float, default=1e-6, help="absolute tolerance, in each value's unit (default 1e-6)")
    p.add_argument("--plots", type=Path, default=None, help="write gait.png (and timeline.png) into this folder")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout instead of a table")
    p.set_defaults(func=run)


def bag_typestore(reader: BagReader):
    """A rosbags typestore knowing every type the bag's schemas define."""
    store = get_typestore(Stores.ROS2_JAZZY)
    for topic in reader.topics.values():
        if topic.type_name not in store.fielddefs:
            types = get_types_from_msg(topic.definition, topic.type_name)
            store.register({k: v for k, v in types.items() if k not in store.fielddefs})
    return store


def _stride(model, msg) -> Solution:
    """The stride Solution of a GaitSolution message (InputError if its joints are not the model's)."""
    names = list(msg.joint_names)
    if names != list(model.coordinate_names):
        raise InputError(f"GaitSolution joints {names} are not the coordinates of model '{model.name}' "
                         f"{list(model.coordinate_names)}")
    n = len(msg.time)
    q = np.asarray(msg.positions, dtype=float).reshape(n, len(names))
    qd = np.asarray(msg.velocities, dtype=float).reshape(n, len(names))
    states = {value_path(model, c): q[:, j] for j, c in enumerate(names)}
    states.update({speed_path(model, c): qd[:, j] for j, c in enumerate(names)})
    if len(msg.muscle_names):
        a = np.asarray(msg.activations, dtype=float).reshape(n, len(msg.muscle_names))
        states.update({activation_path(m): a[:, j] for j, m in enumerate(msg.muscle_names)})
    return Solution(time=np.asarray(msg.time, dtype=float), states=states)


def recompute(bag: Path, recording: list, store, model, settings,
              expected_model_id: str) -> list[RecordedGait]:
    """Every GaitSolution of the bag's `recording` (its messages, read once; `store` knows
    their types), recomputed; InputError for no solution or another model."""
    messages = [m for m in recording if m.topic == SOLUTION_TOPIC]
    if not messages:
        raise InputError(f"bag '{bag}': no {SOLUTION_TOPIC} message")
    structure = gait_structure(model)
    out = []
    for record in messages:
        msg = store.deserialize_cdr(record.data, record.type_name)
        if msg.model_id != expected_model_id:
            raise InputError(f"bag '{bag}': solution of model '{msg.model_id}', but the model given is "
                             f"'{expected_model_id}' (pass --model / --edits)")
        stride = _stride(model, msg)
        belt_velocity = -float(msg.belt_speed)
        outputs = stride_outputs(model, structure, stride, belt_velocity)
        measures = gait_measures(stride_data(model, structure, stride, outputs, belt_velocity), settings.grf_threshold)
        gap = max(float(np.max(np.abs(vector_to_ros(outputs[f"grf_{side}"]) -
                                      np.array([[v.x, v.y, v.z] for v in getattr(msg, f"grf_{foot}")]))))
                  for foot, side in FEET.items())
        out.append(RecordedGait(record.log_time_ns * 1e-9, float(msg.belt_speed), bool(msg.from_cache), stride,
                                outputs, measures, dict(zip(msg.measure_names, map(float, msg.measure_values))), gap,
                                {"objective": float(msg.objective), "starts_tried": int(msg.starts_tried),
                                 "starts_converged": int(msg.starts_converged), "success": bool(msg.success)}))
    return out


def compare(gait: RecordedGait, rtol: float, atol: float) -> list[tuple[str, float, float | None, bool]]:
    """(name, recomputed, published or None, agrees) for every gait measure and the GRFs."""
    rows = []
    for name in GAIT_MEASURES:
        mine, theirs = gait.measures[name], gait.published.get(name)
        rows.append((name, mine, theirs, theirs is not None and abs(mine - theirs) <= atol + rtol * abs(theirs)))
    scale = max(float(np.max(np.abs(gait.outputs[f"grf_{side}"]))) for side in FEET.values())
    rows.append(("grf_max_gap_n", gait.grf_gap_n, 0.0, gait.grf_gap_n <= atol + rtol * scale))
    # the strategy's fields: the objective is the measure's, and a converged solution had a
    # converged start among those tried
    s = gait.strategy
    for name in ("objective", "starts_tried", "starts_converged"):
        theirs = gait.published.get(name)
        rows.append((name, s[name], theirs, theirs is not None and s[name] == theirs))
    counts = 0 <= s["starts_converged"] <= s["starts_tried"] and (s["starts_converged"] >= 1 or not s["success"])
    rows.append(("starts_converged_of_tried", float(s["starts_converged"]), float(s["starts_tried"]), counts))
    return rows


def _plots(model, gaits: list[RecordedGait], bag: Path, t0: float, series: dict,
           folder: Path) -> list[Path]:
    """gait.png (the last solution of each speed) and timeline.png (commands, GRF playback)."""
    from treadgait_ros.plotting.gait_figure import gait_figure

    folder.mkdir(parents=True, exist_ok=True)
    latest = {f"{g.speed:.3f} m/s": g for g in gaits}
    paths = [gait_figure(model, latest, folder / "gait.png", title=f"Recorded gait solutions, {bag.name}")]
    paths.append(_timeline(t0, series, gaits, folder / "timeline.png"))
    return paths


def _series(messages: list, store, body_weight: float) -> tuple[float, dict[str, list]]:
    """The recording's first log time [s since epoch] and, per topic, (s since then, value):
    belt-speed commands [m/s] and the played vertical GRF of each foot [BW]."""
    t0 = min(m.log_time_ns for m in messages) * 1e-9
    series: dict[str, list] = {BELT_SPEED_TOPIC: [], "/grf/left": [], "/grf/right": []}
    for m in messages:
        if m.topic in series:
            msg = store.deserialize_cdr(m.data, m.type_name)
            value = msg.data if m.topic == BELT_SPEED_TOPIC else msg.wrench.force.z / body_weight
            series[m.topic].append((m.log_time_ns * 1e-9 - t0, value))
    return t0, series


def _timeline(t0: float, series: dict, gaits: list[RecordedGait], path: Path) -> Path:
    """Belt-speed commands, published solutions and the played vertical GRFs over the recording."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(11.0, 6.0))
    if series[BELT_SPEED_TOPIC]:
        top.plot(*zip(*series[BELT_SPEED_TOPIC]), label="belt-speed command")
    top.plot([g.log_time_s - t0 for g in gaits], [g.speed for g in gaits], "o", label="gait solution published")
    top.set_ylabel("belt speed (m/s)")
    top.legend()
    for topic in ("/grf/left", "/grf/right"):
        if series[topic]:
            bottom.plot(*zip(*series[topic]), lw=0.8, label=f"{topic} force z")
    bottom.set_ylabel("played vertical GRF (BW)")
    bottom.set_xlabel("time since the first recorded message (s)")
    if bottom.lines:
        bottom.legend()
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run(args) -> int:
    """Recompute, compare, print; exit 0 if all agree, 1 otherwise."""
    if not (args.rtol >= 0 and args.atol >= 0):
        raise InputError(f"tolerances must be >= 0, got rtol {args.rtol}, atol {args.atol}")
    params = load_parameters(args.config, "treadgait_gait") if args.config else None
    settings = load_gait_settings(params).with_overrides(model_file=args.model)
    edits = ModelEdits.from_yaml(args.edits) if args.edits else None
    model = load_model(settings.model_file, edits)
    expected = model_id(settings.model_file, edits)
    reader = BagReader(args.bag)
    recording = reader.read_all()
    store = bag_typestore(reader)
    gaits = recompute(args.bag, recording, store, model, settings, expected)
    report = []
    for g in gaits:
        rows = compare(g, args.rtol, args.atol)
        report.append({"belt_speed_mps": g.speed, "from_cache": g.from_cache, "agrees": all(r[3] for r in rows),
                       "worst": max(rows, key=lambda r: abs(r[1] - r[2]) if r[2] is not None else np.inf)[0],
                       "rows": rows})
    agrees = all(r["agrees"] for r in report)
    t0, series = _series(recording, store, model.total_mass * -model.gravity[1])
    timing = stage_timing(series[BELT_SPEED_TOPIC], [(g.log_time_s - t0, g.speed) for g in gaits])
    plots = _plots(model, gaits, args.bag, t0, series, args.plots) if args.plots else []
    if args.json:
        print(json.dumps({"bag": str(args.bag), "solutions": len(gaits), "agrees": agrees, "rtol": args.rtol,
                          "atol": args.atol, "plots": [str(p) for p in plots],
                          "stages": [{**asdict(t), "in_time": t.in_time, "wait_s": t.wait_s} for t in timing],
                          "results": [{**r, "rows": [dict(zip(("name", "recomputed", "published", "agrees"), row))
                                                     for row in r["rows"]]} for r in report]}))
    else:
        print(f"{args.bag}: {len(gaits)} gait solutions, tolerance {args.atol:g} + {args.rtol:g} x |published|")
        for r in report:
            gaps = [abs(row[1] - row[2]) for row in r["rows"] if row[2] is not None]
            print(f"  {r['belt_speed_mps']:.3f} m/s{' (cache)' if r['from_cache'] else ''}: "
                  f"{'agrees' if r['agrees'] else 'DISAGREES'}, largest gap {max(gaps):.3g} ({r['worst']})")
            for name, mine, theirs, ok in r["rows"]:
                if not ok:
                    print(f"    {name}: recomputed {mine:.9g}, published {theirs}")
        for t in timing:
            print(f"  stage {t.speed:.3f} m/s, {t.start_s:.1f}-{t.end_s:.1f} s: " +
                  (f"gait ready {t.wait_s:.1f} s after it began" if t.in_time else "NO gait before it ended"))
        for p in plots:
            print(f"  wrote {p}")
    return 0 if agrees else 1
