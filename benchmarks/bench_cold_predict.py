"""A cold `treadgait predict` of this checkout beside a baseline commit's, in one run.

    git worktree add /tmp/treadgait-baseline 8006428
    .venv/bin/python -m benchmarks.bench_cold_predict --baseline /tmp/treadgait-baseline \
        [--speed 1.2] [--warm-speed 1.3] [--intervals 50] [--work DIR]

Each predict is its own process (the baseline's imports its own package from the worktree, with
this venv), started from nothing: model load, builds, tracking guess, prediction, measures and
files, with the problems compiled beforehand (`treadgait compile`, timed; instant when this
machine has compiled them) and once more on CasADi's virtual machine (TREADGAIT_COMPILE=off).
Prints, for each: wall time, peak resident memory of the process (getrusage of the
child), IPOPT iterations of tracking and prediction, solver builds, objective and step; then
the ratios baseline / ours. Then a warm re-solve of ours at --warm-speed from our cold result
(`--guess`), as a fraction of our cold wall time (whole processes, and builds plus solves), and
its objective against a cold prediction at --warm-speed; and both in one running process (what
a planner pays: its problems built by the cold solve, no files).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def intervals_flag(source: Path) -> str:
    """The mesh option of the predict in `source`: `--intervals`, or `--mesh` before 2026-12-16."""
    env = dict(os.environ, PYTHONPATH=str(source))
    usage = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "predict", "--help"],
                           cwd=source, env=env, capture_output=True, text=True).stdout
    return "--intervals" if "--intervals" in usage else "--mesh"


def run_measured(cmd: list[str], **popen) -> tuple[str, int, float, float]:
    """Run a process to its end: (its stdout when piped, exit code, wall time s, peak resident
    memory MB of the process, from its wait4 rusage)."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, text=True, **popen)
    stdout = proc.stdout.read() if proc.stdout else ""
    _, status, usage = os.wait4(proc.pid, 0)
    return stdout, os.waitstatus_to_exitcode(status), time.perf_counter() - start, usage.ru_maxrss / 1024


def compile_problems(config: Path | None = None) -> dict:
    """`treadgait compile` of this checkout (settings `config`, default its own), printed:
    wall time (s) and exit code. Instant when this machine has compiled the problems."""
    cmd = [sys.executable, "-m", "treadgait_ros.cli.main", "compile"]
    if config is not None:
        cmd += ["--config", str(config)]
    output, code, wall, _ = run_measured(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    print(output.strip())
    print(f"treadgait compile: {wall:.1f} s, exit {code}")
    return {"wall_s": wall, "exit_code": code}


def run_predict(source: Path, out: Path, speed: float, mesh: int, guess: Path | None = None,
                config: Path | None = None, env: dict | None = None, overground: bool = False) -> dict:
    """One predict process from the package in `source` (settings `config`, default its own;
    `env`: further environment variables; `overground`: speed is the walking speed over fixed
    ground); its measures plus wall time (s) and peak resident memory (MB)."""
    cmd = [sys.executable, "-m", "treadgait_ros.cli.main", "predict", "--belt-speed", str(speed),
           intervals_flag(source), str(mesh), "--out", str(out), "--json"]
    if guess is not None:
        cmd += ["--guess", str(guess)]
    if config is not None:
        cmd += ["--config", str(config)]
    if overground:
        cmd.append("--overground")
    env = dict(os.environ, PYTHONPATH=str(source), MPLBACKEND="Agg", **(env or {}))
    stdout, code, wall, rss = run_measured(cmd, cwd=source, env=env, stdout=subprocess.PIPE,
                                           stderr=subprocess.DEVNULL)
    lines = [line for line in stdout.splitlines() if line.startswith("{")]
    measures = json.loads((out / "measures.json").read_text()) if (out / "measures.json").exists() else {}
    if lines:
        measures.update(json.loads(lines[-1]))
    measures.update({"wall_s": wall, "peak_rss_mb": rss, "exit_code": code})
    return measures


def in_running_process(speed: float, warm_speed: float, mesh: int) -> dict:
    """What a running planner pays: a process that solves `speed` cold (building its problems)
    and then `warm_speed` warm from that result, both timed in it (s), as GaitService.predict
    calls (no files, no figures); its peak resident memory (MB)."""
    probe = ("import json, sys, time\n"
             "from treadgait_ros.planning import GaitService\n"
             "service = GaitService.from_files(intervals=int(sys.argv[3]))\n"
             "t = time.perf_counter()\n"
             "cold = service.predict(service.surface(float(sys.argv[1])))\n"
             "cold_s, t = time.perf_counter() - t, time.perf_counter()\n"
             "warm = service.predict(service.surface(float(sys.argv[2])), cold.half)\n"
             "warm_s = time.perf_counter() - t\n"
             "print(json.dumps({'cold_s': cold_s, 'warm_s': warm_s, 'cold_objective': cold.measures['objective'], "
             "'objective': warm.measures['objective'], 'iterations': warm.measures['iterations'], "
             "'converged': warm.measures['converged'], 'solve_time_s': warm.measures['solve_time_s']}))\n")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    stdout, code, wall, rss = run_measured([sys.executable, "-c", probe, str(speed), str(warm_speed), str(mesh)],
                                           cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    lines = [line for line in stdout.splitlines() if line.startswith("{")]
    return {**(json.loads(lines[-1]) if lines else {}), "wall_s": wall, "peak_rss_mb": rss, "exit_code": code}


def row(name: str, m: dict) -> str:
    return (f"{name:>22} {m['wall_s']:8.1f} {m['peak_rss_mb']:8.0f} "
            f"{m.get('tracking_iterations', 0):>6} {m.get('iterations', 0):>6} "
            f"{m.get('solver_build_s', float('nan')):7.1f} "
            f"{m.get('objective', float('nan')):10.5f} {m.get('step_time_s') or float('nan'):7.3f}"
            f"  {m.get('status')}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, required=True, help="worktree of the baseline commit")
    parser.add_argument("--speed", type=float, default=1.2)
    parser.add_argument("--warm-speed", type=float, default=1.3)
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--work", type=Path, default=None)
    parser.add_argument("--skip-baseline", action="store_true")
    args = parser.parse_args()
    work = args.work or Path(tempfile.mkdtemp(prefix="bench_cold_"))
    work.mkdir(parents=True, exist_ok=True)
    compile_problems()   # once per machine (instant when already done)
    results = {"ours": run_predict(REPO, work / "ours", args.speed, args.intervals)}
    results["ours_warm"] = run_predict(REPO, work / "ours_warm", args.warm_speed, args.intervals,
                                       guess=work / "ours" / "half_cycle.json")
    results["ours_cold_at_warm_speed"] = run_predict(REPO, work / "ours_cold_warm_speed", args.warm_speed,
                                                     args.intervals)
    running = in_running_process(args.speed, args.warm_speed, args.intervals)
    results["ours_virtual_machine"] = run_predict(REPO, work / "ours_vm", args.speed, args.intervals,
                                                  env={"TREADGAIT_COMPILE": "off"})
    if not args.skip_baseline:
        results["baseline"] = run_predict(args.baseline.resolve(), work / "baseline", args.speed,
                                          args.intervals)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"{platform.system()} {platform.release()}; mesh {args.intervals}, {args.speed} m/s treadmill")
    print(f"{'':>22} {'wall s':>8} {'RSS MB':>8} {'track':>6} {'pred':>6} {'build':>7} {'objective':>10} {'step s':>7}")
    for name, m in results.items():
        print(row(name, m))
    ours, warm, other = results["ours"], results["ours_warm"], results["ours_cold_at_warm_speed"]

    def solving(m):
        return m.get("solver_build_s", 0.0) + m.get("solve_time_s", 0.0)

    print(f"warm {args.warm_speed} m/s / cold {args.speed} m/s: process wall {warm['wall_s'] / ours['wall_s']:.3f}, "
          f"builds + solves {solving(warm) / solving(ours):.3f} ({solving(warm):.1f} s / {solving(ours):.1f} s)")
    print(f"warm / cold objective at {args.warm_speed} m/s: {warm['objective'] / other['objective']:.6f}")
    if running.get("warm_s"):
        print(f"in a running process (a planner): cold {running['cold_s']:.1f} s, then warm {args.warm_speed} m/s "
              f"{running['warm_s']:.2f} s ({running['iterations']} iterations, objective {running['objective']:.7f}); "
              f"warm / cold process wall {running['warm_s'] / ours['wall_s']:.3f}, "
              f"warm / cold in that process {running['warm_s'] / running['cold_s']:.3f}")
    results["ours_running_process"] = running
    vm = results["ours_virtual_machine"]
    print(f"virtual machine / compiled C: wall {vm['wall_s'] / ours['wall_s']:.2f}, iterations "
          f"{vm.get('iterations')} / {ours.get('iterations')}, objective {vm['objective'] / ours['objective']:.9f}; "
          f"evaluation: {ours.get('evaluation')!r} / {vm.get('evaluation')!r}")
    for name, m in results.items():
        if m.get("iterations"):
            print(f"{name}: {m['solve_time_s'] / m['iterations']:.3f} s per IPOPT iteration "
                  f"({m['iterations']} iterations, {m['solve_time_s']:.1f} s of solves)")
    if "baseline" in results:
        base = results["baseline"]
        print(f"baseline / ours: wall {base['wall_s'] / ours['wall_s']:.2f}, "
              f"memory {base['peak_rss_mb'] / ours['peak_rss_mb']:.2f}, "
              f"objective ours / baseline {ours['objective'] / base['objective']:.3f}")
    (work / "bench_cold_predict.json").write_text(json.dumps(results, indent=1, default=str))
    print(f"report: {work / 'bench_cold_predict.json'}")


if __name__ == "__main__":
    main()
