"""Our 1.2 m/s gait prediction beside OpenSim Moco's on the same problem, and a warm re-solve.

    .venv/bin/python -m benchmarks.bench_predict_vs_moco [--intervals 50] [--scheme hermite-simpson]
        [--speed 1.2] [--warm-speed 1.3] [--skip-moco] [--ours-report FILE] [--moco-result FILE]
        [--work DIR] [--out FILE]

Overground for both (Moco's treadmill variant does not track, see benchmarks/README.md).
1. our tracking solution at `speed` (the guess of both predictions);
2. ours, cold: build the predictive problem and its solver, solve from the tracking guess;
3. ours, warm: the same built problem (solver already built) at `warm_speed` from the cold
   solution, as GaitPredictor.predict warm-starts across speeds (its values; multipliers are
   reused only at the same speed);
4. Moco (benchmarks/moco_predict.py in .venv-opensim, one thread like ours): the same model,
   scheme, mesh, bounds, periodicity pairs, tolerances and guess; its IPOPT log goes to
   WORK/moco.log. --moco-result reads a RESULT.json of an earlier run of the same request
   (WORK/moco_request.json), --ours-report our side from an earlier --out report.
Prints wall times (s), iterations, objectives, durations (s), the Moco/ours ratio, the
warm/cold ratio, the joint-angle RMSE between the two 1.2 m/s solutions
(deg, on normalized time) and the machine; --out writes the same as JSON.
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

from treadgait_ros.io.solution_files import read_solution, write_solution
from treadgait_ros.models import load_model
from treadgait_ros.oracle.runner import clean_env, opensim_python
from treadgait_ros.problems.gait_prediction import JOINT_ANGLES, GaitPredictor
from treadgait_ros.problems.surface import Surface
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.models.naming import value_path

MOCO_SCRIPT = Path(__file__).with_name("moco_predict.py")
PERIODICITY = re.compile(r"^bilateral periodicity (.+)\(tf\)=(.+)\(t0\)$")
TOLERANCE = 1e-4
THREADS = 1  # CasADi's IPOPT with MUMPS runs our solve on one thread; Moco gets the same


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
    """Run moco_predict.py on the request in .venv-opensim; its result dict."""
    request_path, result_path = work / "moco_request.json", work / "moco_result.json"
    request_path.write_text(json.dumps(request, indent=1))
    with open(work / "moco.log", "w") as log:
        proc = subprocess.run([str(opensim_python()), str(MOCO_SCRIPT), str(request_path.resolve()),
                               str(result_path.resolve())], env=clean_env(), stdout=log,
                              stderr=subprocess.STDOUT, cwd=work)  # Moco's stop file and log go there
    if not result_path.exists():
        raise RuntimeError(f"Moco run failed (exit {proc.returncode}), see {work / 'moco.log'}")
    return json.loads(result_path.read_text())


def progress(stage: str, info) -> None:
    """Every 25th IPOPT iteration on stderr (long solves stay visible)."""
    if info.iteration % 25 == 0:
        print(f"{stage}: iteration {info.iteration}, objective {info.objective:.5g}, "
              f"infeasibility {info.infeasibility:.2g}, {info.elapsed_s:.0f} s", file=sys.stderr)


def ours(predictor: GaitPredictor, surface: Surface, guess) -> tuple[dict, object]:
    """Time one prediction: (facts, half-cycle solution). Problem and solver builds are
    included the first time (problem_build_s, solver_build_s)."""
    start = time.perf_counter()
    predictor.problem("predictive", surface.kind)
    problem_build = time.perf_counter() - start
    result = predictor.predict(surface, guess=guess, progress=progress)
    half = result.half
    facts = {"speed_mps": surface.speed, "total_wall_time_s": time.perf_counter() - start,
             "problem_build_s": problem_build, "solver_build_s": float(half.meta["build_time_s"]),
             "ipopt_time_s": float(half.solve_time_s), "iterations": int(half.iterations),
             "status": half.status, "success": bool(half.success),
             "objective": float(half.objective), "duration_s": float(half.duration),
             "warm_start": bool(half.meta.get("warm_start", False))}
    return facts, half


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


def table(report: dict) -> str:
    """The report as a text table."""
    rows = [("", "ours cold", "ours warm", "Moco")]
    runs = [report["ours_cold"], report["ours_warm"], report.get("moco") or {}]
    for key, fmt in (("speed_mps", "{:.2f}"), ("total_wall_time_s", "{:.1f}"),
                     ("problem_build_s", "{:.1f}"), ("solver_build_s", "{:.1f}"),
                     ("setup_time_s", "{:.1f}"), ("ipopt_time_s", "{:.1f}"), ("iterations", "{}"),
                     ("status", "{}"), ("objective", "{:.5g}"), ("duration_s", "{:.4f}")):
        rows.append((key, *(fmt.format(r[key]) if key in r else "-" for r in runs)))
    width = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, width)) for r in rows]
    lines.append(f"wall time, warm/cold: {report['warm_over_cold']:.3f}")
    if "moco_over_ours" in report:
        lines.append(f"Moco/ours wall time: {report['moco_over_ours']:.1f} (iterations "
                     f"{report['moco']['iterations']} vs {report['ours_cold']['iterations']})")
        lines.append(f"objective, Moco - ours: {report['objective_difference']:.3g} "
                     f"({report['objective_relative_difference']:.2%})")
        lines.append("joint-angle RMSE Moco vs ours (deg): " + ", ".join(
            f"{k} {v:.2f}" for k, v in report["joint_rmse_deg"].items()))
    m = report["machine"]
    lines.append(f"machine: {m['platform']}, {m['cpu']}, {m['cpu_count']} CPUs, load average "
                 f"{m['load_average'][0]:.2f}; threads {THREADS} each")
    return "\n".join(lines)


def run_ours(predictor: GaitPredictor, args, work: Path) -> dict:
    """Tracking, cold and warm (see the module docstring): the report's part on us."""
    surface = Surface("overground", args.speed)
    start = time.perf_counter()
    tracking = predictor.track(surface, lambda info: progress("tracking", info))
    report = {"tracking": {"total_wall_time_s": time.perf_counter() - start,
                           "iterations": int(tracking.iterations), "status": tracking.status,
                           "solution": str(write_solution(tracking, work / "tracking_guess.json"))}}
    report["ours_cold"], cold = ours(predictor, surface, tracking)
    report["ours_cold"]["solution"] = str(write_solution(cold, work / "ours_cold.json"))
    warm_surface = Surface("overground", args.warm_speed)
    report["ours_warm"], _ = ours(predictor, warm_surface, cold)
    report["warm_over_cold"] = (report["ours_warm"]["total_wall_time_s"]
                                / report["ours_cold"]["total_wall_time_s"])
    return report


def compare(model, report: dict, moco: dict) -> None:
    """Add Moco's run, the ratio and the differences of the solutions to the report."""
    cold = report["ours_cold"]
    moco["speed_mps"] = cold["speed_mps"]
    moco["ipopt_time_s"] = moco["solver_duration_s"]
    report["moco"] = moco
    report["moco_over_ours"] = moco["total_wall_time_s"] / cold["total_wall_time_s"]
    report["objective_difference"] = moco["objective"] - cold["objective"]
    report["objective_relative_difference"] = report["objective_difference"] / cold["objective"]
    report["joint_rmse_deg"] = joint_rmse_deg(model, read_solution(cold["solution"]),
                                              json.loads(Path(moco["solution_json"]).read_text()))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, default=50, help="mesh intervals")
    parser.add_argument("--scheme", default="hermite-simpson")
    parser.add_argument("--speed", type=float, default=1.2, help="m/s")
    parser.add_argument("--warm-speed", type=float, default=1.3, help="m/s")
    parser.add_argument("--skip-moco", action="store_true", help="ours only")
    parser.add_argument("--ours-report", help="our side from an earlier --out report")
    parser.add_argument("--moco-result", help="RESULT.json of an earlier moco_predict.py run")
    parser.add_argument("--work", help="directory for the guess, Moco's files and log")
    parser.add_argument("--out", help="write the report as JSON here")
    args = parser.parse_args(argv)
    work = Path(args.work or tempfile.mkdtemp(prefix="bench_predict_"))
    work.mkdir(parents=True, exist_ok=True)

    settings = load_gait_settings().with_overrides(
        intervals=args.intervals, scheme=args.scheme, tolerance=TOLERANCE, constraint_tolerance=TOLERANCE)
    model = load_model(settings.model_file)
    predictor = GaitPredictor(model, settings)
    report = {"machine": machine(), "intervals": args.intervals, "scheme": args.scheme,
              "tolerance": TOLERANCE, "surface": "overground", "threads": THREADS}
    if args.ours_report:
        earlier = json.loads(Path(args.ours_report).read_text())
        if (earlier["intervals"], earlier["scheme"]) != (args.intervals, args.scheme):
            parser.error(f"{args.ours_report} is for mesh {earlier['intervals']}, "
                         f"scheme {earlier['scheme']}")
        report.update({k: v for k, v in earlier.items() if k.startswith(("ours_", "tracking"))
                       or k.endswith("_over_cold")})
    else:
        report.update(run_ours(predictor, args, work))
    if not args.skip_moco:
        if args.moco_result:
            moco = json.loads(Path(args.moco_result).read_text())
        else:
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
