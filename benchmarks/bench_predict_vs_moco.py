"""OpenSim Moco's gait prediction beside a whole cold `treadgait predict` on the same problem.

    .venv/bin/python -m benchmarks.bench_predict_vs_moco [--intervals 50] [--scheme hermite-simpson]
        [--speed 1.2] [--skip-moco] [--ours-report FILE] [--moco-result FILE] [--work DIR] [--out FILE]

Overground for both (Moco's treadmill variant does not track, see benchmarks/README.md), with
config/gait.yaml's settings with config/paper_gait.yaml (Moco's example's bounds and cost) at this
mesh, scheme and tolerance (WORK/settings.yaml):
1. `treadgait compile` of those settings, timed apart (once per machine; instant when done);
2. ours: one cold `treadgait predict --overground` process of this checkout at `speed`, one
   evaluation thread, timed to its end: model load, builds, the strategy's start from the
   reference, solves, measures and files (WORK/ours);
3. Moco's guess: our tracking solution at `speed`, solved in this process, timed apart;
4. Moco: benchmarks/moco_predict.py in .venv-opensim, one thread, the same model, scheme, mesh,
   bounds, periodicity pairs and tolerances, from that guess; its process timed to its end, its
   IPOPT log in WORK/moco.log. --moco-result reads the RESULT.json (WORK/moco_result.json) of an
   earlier run of the same request (WORK/moco_request.json), --ours-report our side from an
   earlier --out report.
Prints each process's wall time (s) and peak resident memory (MB, wait4 rusage), iterations,
objectives, step durations (s), Moco / ours in wall time, the joint-angle RMSE between the two
solutions (deg, on normalized time) and the machine; --out writes the same as JSON.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from benchmarks.bench_cold_predict import REPO, compile_problems, run_measured, run_predict
from treadgait_ros.collocation.compiled_functions import COMPILE_ENV
from treadgait_ros.io.solution_files import read_solution, write_solution
from treadgait_ros.models.naming import value_path
from treadgait_ros.oracle.runner import clean_env, opensim_python
from treadgait_ros.problems.gait_prediction import JOINT_ANGLES, GaitPredictor
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.surface import Surface
from treadgait_ros.settings import config_dir, load_parameters
from treadgait_ros.sweeps.sweep_config import GAIT_NODE, gait_parameters

MOCO_SCRIPT = Path(__file__).with_name("moco_predict.py")
PERIODICITY = re.compile(r"^bilateral periodicity (.+)\(tf\)=(.+)\(t0\)$")
TOLERANCE = 1e-4
THREADS = 1  # our IPOPT (MUMPS) and point functions on one thread; Moco gets the same
ONE_THREAD = {"TREADGAIT_THREADS": str(THREADS)}


def machine() -> dict:
    """Platform, CPU model and count, load average at the call."""
    cpu = platform.processor()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        names = re.findall(r"model name\s*:\s*(.+)", cpuinfo.read_text())
        cpu = names[0] if names else cpu
    return {"platform": platform.platform(), "cpu": cpu, "cpu_count": os.cpu_count(),
            "python": platform.python_version(), "load_average": list(os.getloadavg())}


def _bounds(pair) -> list | None:
    """[lo, hi] as floats, or None when unbounded on both sides."""
    lo, hi = (float(v) for v in pair)
    return None if np.isinf(lo) and np.isinf(hi) else [lo, hi]


def moco_request(problem, settings, speed: float, guess_path: Path, out_dir: Path) -> dict:
    """The request of moco_predict.py for a built predictive problem (its bounds and pairs)."""
    ocp = problem.ocp
    groups = {"states": {}, "controls": {}}
    for v in ocp.variables:
        if v.kind in ("state", "control"):
            groups[v.kind + "s"][v.name] = {"bounds": _bounds((v.lower, v.upper)),
                                            "initial": _bounds(v.initial),
                                            "final": _bounds(v.final)}
    pairs = [list(m.groups()) for c in ocp.boundary_constraints if (m := PERIODICITY.match(c.name))]
    return {"model": str(Path(settings.model_file).resolve()), "guess": str(guess_path),
            "out_dir": str(out_dir), "speed": speed, "scheme": settings.scheme,
            "intervals": settings.intervals, "tolerance": settings.tolerance,
            "constraint_tolerance": settings.constraint_tolerance,
            "max_iterations": settings.max_iterations, "threads": THREADS,
            "effort_exponent": settings.effort_exponent, "time_bounds": list(ocp.tf_bounds),
            **groups, "periodic_pairs": pairs}


def run_moco(request: dict, work: Path) -> dict:
    """Run moco_predict.py on the request in .venv-opensim: its RESULT.json with the process's
    wall time (s), peak resident memory (MB) and exit code added (and written back)."""
    request_path, result_path = work / "moco_request.json", work / "moco_result.json"
    request_path.write_text(json.dumps(request, indent=1))
    with open(work / "moco.log", "w") as log:
        _, code, wall, rss = run_measured([str(opensim_python()), str(MOCO_SCRIPT), str(request_path.resolve()),
                                           str(result_path.resolve())], env=clean_env(), stdout=log,
                                          stderr=subprocess.STDOUT, cwd=work)  # Moco's stop file and log go there
    if not result_path.exists():
        raise RuntimeError(f"Moco run failed (exit {code}), see {work / 'moco.log'}")
    result = json.loads(result_path.read_text())
    result.update({"wall_s": wall, "peak_rss_mb": rss, "exit_code": code})
    result_path.write_text(json.dumps(result, indent=1))
    return result


def progress(stage: str, info) -> None:
    """Every 25th IPOPT iteration on stderr (long solves stay visible)."""
    if info.iteration % 25 == 0:
        print(f"{stage}: iteration {info.iteration}, objective {info.objective:.5g}, "
              f"infeasibility {info.infeasibility:.2g}, {info.elapsed_s:.0f} s", file=sys.stderr)


def run_ours(speed: float, intervals: int, config: Path, work: Path) -> dict:
    """The cold predict process (module docstring, 2.): its wall time (s), peak resident memory
    (MB), iterations (summed over the chosen start's phases, listed in `phases`), objective, step
    time (s) and half-cycle solution file."""
    out = work / "ours"
    m = run_predict(REPO, out, speed, intervals, config=config, env=ONE_THREAD, overground=True)
    if "objective" not in m:
        raise RuntimeError(f"our predict failed (exit {m['exit_code']}), output folder {out}")
    chosen = m["starts"][m["chosen_index"]]
    keys = ("wall_s", "peak_rss_mb", "exit_code", "converged", "status", "iterations", "solve_time_s",
            "solver_build_s", "objective", "step_time_s", "chosen_start", "evaluation")
    return {"speed_mps": speed, **{k: m[k] for k in keys},
            "phases": " + ".join(str(p["iterations"]) for p in chosen["phases"]),
            "solution": str(out / "half_cycle.json")}


def tracking_guess(predictor: GaitPredictor, speed: float, work: Path) -> dict:
    """Our overground tracking solution at `speed` (Moco's guess), solved in this process:
    wall time (s, with the tracking problem's build), iterations, status, file."""
    start = time.perf_counter()
    tracking = predictor.track(Surface("overground", speed), lambda info: progress("tracking", info))
    return {"wall_s": time.perf_counter() - start, "iterations": int(tracking.iterations),
            "status": tracking.status, "solution": str(write_solution(tracking, work / "tracking_guess.json"))}


def joint_rmse_deg(model, a, b: dict) -> dict:
    """RMSE (deg) of each joint angle between solution a and solution dict b, on normalized time."""
    phase = np.linspace(0.0, 1.0, 101)
    ta = (a.time - a.time[0]) / (a.time[-1] - a.time[0])
    tb = np.asarray(b["time"]) - b["time"][0]
    tb = tb / tb[-1]
    out = {}
    for name in (n for n in model.coordinate_names if n.rsplit("_", 1)[0] in JOINT_ANGLES):
        path = value_path(model, name)
        diff = np.interp(phase, ta, a[path]) - np.interp(phase, tb, np.asarray(b["states"][path]))
        out[name] = float(np.rad2deg(np.sqrt(np.mean(diff ** 2))))
    return out


ROWS = (("process wall time (s)", "{:.1f}", "wall_s", "wall_s"),
        ("peak resident memory (MB)", "{:.0f}", "peak_rss_mb", "peak_rss_mb"),
        ("solver builds / Moco setup (s)", "{:.1f}", "solver_build_s", "setup_time_s"),
        ("IPOPT (s)", "{:.1f}", "solve_time_s", "solver_duration_s"),
        ("iterations", "{}", "iterations", "iterations"), ("phases", "{}", "phases", None),
        ("status", "{}", "status", "status"), ("objective", "{:.5g}", "objective", "objective"),
        ("step time (s)", "{:.4f}", "step_time_s", "duration_s"))


def table(report: dict) -> str:
    """The report as a text table."""
    ours, moco = report["ours"], report.get("moco") or {}
    rows = [("", f"ours {ours['speed_mps']:g} m/s", "Moco")]
    for label, fmt, ours_key, moco_key in ROWS:
        rows.append((label, *(fmt.format(r[k]) if k in r else "-" for r, k in ((ours, ours_key), (moco, moco_key)))))
    width = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, width)) for r in rows]
    lines.append(f"ours: start {ours['chosen_start']}, {ours['evaluation']}; treadgait compile "
                 f"{report['compile']['wall_s']:.1f} s (exit {report['compile']['exit_code']}), not in the total")
    if "tracking" in report:
        t = report["tracking"]
        lines.append(f"Moco's guess, our tracking: {t['wall_s']:.1f} s, {t['iterations']} iterations, "
                     f"{t['status']} (not in either total)")
    if "moco_over_ours" in report:
        unconverged = [name for name, ok in (("ours", ours["converged"]), ("Moco", moco["success"])) if not ok]
        lines.append(f"Moco / ours, process wall time: {report['moco_over_ours']:.1f}; peak memory "
                     f"{report['moco_rss_over_ours']:.2f}"
                     + (f" (not converged: {', '.join(unconverged)})" if unconverged else ""))
        lines.append(f"objective, Moco - ours: {report['objective_difference']:.3g} "
                     f"({report['objective_relative_difference']:.2%})")
        lines.append("joint-angle RMSE Moco vs ours (deg): " + ", ".join(
            f"{k} {v:.2f}" for k, v in report["joint_rmse_deg"].items()))
    m = report["machine"]
    lines.append(f"machine: {m['platform']}, {m['cpu']}, {m['cpu_count']} CPUs, load average "
                 f"{m['load_average'][0]:.2f}; threads {THREADS} each")
    return "\n".join(lines)


def compare(model, report: dict, moco: dict) -> None:
    """Add Moco's run, the ratios and the differences of the solutions to the report."""
    ours = report["ours"]
    moco["speed_mps"] = ours["speed_mps"]
    report["moco"] = moco
    report["moco_over_ours"] = moco["wall_s"] / ours["wall_s"]
    report["moco_rss_over_ours"] = moco["peak_rss_mb"] / ours["peak_rss_mb"]
    report["objective_difference"] = moco["objective"] - ours["objective"]
    report["objective_relative_difference"] = report["objective_difference"] / ours["objective"]
    report["joint_rmse_deg"] = joint_rmse_deg(model, read_solution(ours["solution"]),
                                              json.loads(Path(moco["solution_json"]).read_text()))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, default=50, help="mesh intervals")
    parser.add_argument("--scheme", default="hermite-simpson")
    parser.add_argument("--speed", type=float, default=1.2, help="m/s")
    parser.add_argument("--skip-moco", action="store_true", help="ours only")
    parser.add_argument("--ours-report", help="our side from an earlier --out report")
    parser.add_argument("--moco-result", help="RESULT.json of an earlier run of this benchmark's Moco")
    parser.add_argument("--work", help="directory for settings, our files, the guess, Moco's files and log")
    parser.add_argument("--out", help="write the report as JSON here")
    args = parser.parse_args(argv)
    work = Path(args.work or tempfile.mkdtemp(prefix="bench_predict_")).resolve()
    work.mkdir(parents=True, exist_ok=True)

    paper = load_parameters(config_dir() / "paper_gait.yaml", GAIT_NODE)   # Moco's example's problem
    params = gait_parameters({**paper, "intervals": args.intervals, "scheme": args.scheme, "tolerance": TOLERANCE,
                              "constraint_tolerance": TOLERANCE}, None)
    config = work / "settings.yaml"
    config.write_text(yaml.safe_dump({GAIT_NODE: {"ros__parameters": params}}))
    settings = load_gait_settings(params)
    model = settings.load_model()
    report = {"machine": machine(), "intervals": args.intervals, "scheme": args.scheme,
              "tolerance": TOLERANCE, "surface": "overground", "speed_mps": args.speed, "threads": THREADS}
    if args.ours_report:
        earlier = json.loads(Path(args.ours_report).read_text())
        if (earlier["intervals"], earlier["scheme"], earlier["speed_mps"]) != (args.intervals, args.scheme, args.speed):
            parser.error(f"{args.ours_report} is for mesh {earlier['intervals']}, scheme {earlier['scheme']}, "
                         f"{earlier['speed_mps']} m/s")
        report.update({k: earlier[k] for k in ("compile", "ours")})
    else:
        report["compile"] = compile_problems(config)
        report["ours"] = run_ours(args.speed, args.intervals, config, work)
    if not args.skip_moco:
        if args.moco_result:
            moco = json.loads(Path(args.moco_result).read_text())
            if "wall_s" not in moco:
                parser.error(f"{args.moco_result} has no process wall time: not written by this benchmark")
        else:
            # this process's builds: on one thread, and no background compile beside Moco
            os.environ.update(ONE_THREAD, **{COMPILE_ENV: "off"})
            predictor = GaitPredictor(model, settings)
            report["tracking"] = tracking_guess(predictor, args.speed, work)
            request = moco_request(predictor.problem("predictive", "overground"), settings,
                                   args.speed, Path(report["tracking"]["solution"]), work)
            moco = run_moco(request, work)
        compare(model, report, moco)
    report["machine"]["load_average_end"] = list(os.getloadavg())
    print(table(report))
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
