"""Solve the overground gait prediction with OpenSim Moco (MocoCasADiSolver), in .venv-opensim.

    .venv-opensim/bin/python benchmarks/moco_predict.py REQUEST.json RESULT.json

REQUEST (written by bench_predict_vs_moco.py from our built problem, names as in our solutions):
model (.osim), guess (our solution .json), out_dir, speed (m/s), scheme, intervals, tolerance,
constraint_tolerance, max_iterations, threads, effort_exponent, time_bounds [lo, hi] (s),
states / controls: name -> {bounds, initial, final} ([lo, hi] or null, SI units),
periodic_pairs: [[a, b], ...] meaning a at the final time equals b at the initial time.

The problem: implicit multibody dynamics, the model's muscles as they are, effort
sum |control|^p integrated and divided by the centre-of-mass displacement, average speed as
an endpoint constraint, the periodicity pairs. The guess is written as a MocoTrajectory
(out_dir/moco_guess.sto) and read back by the solver. RESULT: wall times (s), iterations,
status, objective, duration (s) and the solution (out_dir/moco_solution.sto, and as our
solution .json under solution_json, our names).
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import opensim as osim

SCHEMES = {"hermite-simpson": "hermite-simpson", "trapezoidal": "trapezoidal",
           "radau": "legendre-gauss-radau-3"}


def moco_names(ours, theirs) -> dict[str, str]:
    """Our name -> Moco's: equal, or the one Moco name that ends with ours (e.g. /forceset/...)."""
    out = {}
    for name in ours:
        matches = [t for t in theirs if t == name] or [t for t in theirs if t.endswith(name)]
        if len(matches) != 1:
            raise ValueError(f"no unique Moco name for {name!r}: {matches}")
        out[name] = matches[0]
    return out


def _bounds(pair) -> list:
    """A request's [lo, hi] or null as Moco bounds ([] = unset)."""
    return [] if pair is None else [float(v) for v in pair]


def build_study(req: dict) -> tuple[osim.MocoStudy, osim.MocoCasADiSolver, dict]:
    """The MocoStudy of the request, its solver, and our-name -> Moco-name map."""
    study = osim.MocoStudy()
    study.setName("gait_prediction")
    problem = study.updProblem()
    problem.setModelProcessor(osim.ModelProcessor(req["model"]))
    problem.setTimeBounds(osim.MocoInitialBounds(0.0), osim.MocoFinalBounds(*req["time_bounds"]))

    solver = study.initCasADiSolver()
    solver.set_transcription_scheme(SCHEMES[req["scheme"]])
    solver.set_num_mesh_intervals(int(req["intervals"]))
    solver.set_multibody_dynamics_mode("implicit")
    solver.set_minimize_implicit_multibody_accelerations(False)
    # ours keeps midpoint controls free (separated Hermite-Simpson)
    solver.set_interpolate_control_mesh_interior_points(False)
    solver.set_optim_convergence_tolerance(float(req["tolerance"]))
    solver.set_optim_constraint_tolerance(float(req["constraint_tolerance"]))
    solver.set_optim_max_iterations(int(req["max_iterations"]))
    threads = int(req["threads"])
    solver.set_parallel(0 if threads == 1 else threads)  # Moco: 0 serial, 1 all cores, n threads
    solver.set_verbosity(2)

    template = solver.createGuess()
    names = moco_names(list(req["states"]), list(template.getStateNames()))
    names.update(moco_names(list(req["controls"]), list(template.getControlNames())))
    for name, info in req["states"].items():
        problem.setStateInfo(names[name], _bounds(info["bounds"]), _bounds(info["initial"]),
                             _bounds(info["final"]))
    for name, info in req["controls"].items():
        problem.setControlInfo(names[name], _bounds(info["bounds"]), _bounds(info["initial"]),
                               _bounds(info["final"]))

    periodicity = osim.MocoPeriodicityGoal("periodicity")
    controls = set(req["controls"])
    for a, b in req["periodic_pairs"]:
        pair = osim.MocoPeriodicityGoalPair(names[b], names[a])  # (initial, final)
        (periodicity.addControlPair if a in controls else periodicity.addStatePair)(pair)
    problem.addGoal(periodicity)
    speed = osim.MocoAverageSpeedGoal("speed")
    speed.set_desired_average_speed(float(req["speed"]))
    speed.setMode("endpoint_constraint")
    problem.addGoal(speed)
    effort = osim.MocoControlGoal("effort", 1.0)
    effort.setExponent(int(req["effort_exponent"]))
    effort.setDivideByDisplacement(True)
    problem.addGoal(effort)
    return study, solver, names


def write_guess(solver: osim.MocoCasADiSolver, names: dict, guess_file: str, path: Path) -> Path:
    """Our solution (.json) as a MocoTrajectory .sto on its own time points; accelerations
    from our der(speed) series, other variables from the solver's default guess."""
    ours = json.loads(Path(guess_file).read_text())
    time_s = np.asarray(ours["time"], float)
    guess = solver.createGuess()
    guess.resampleWithNumTimes(time_s.size)
    guess.setTime(osim.Vector(time_s.tolist()))
    for group, setter in (("states", guess.setState), ("controls", guess.setControl)):
        for name, values in ours[group].items():
            if name in names:
                setter(names[name], osim.Vector(list(map(float, values))))
    accelerations = set(guess.getDerivativeNames())
    for name, values in ours.get("derivatives", {}).items():
        speed = name[len("der("):-1]
        accel = names.get(speed, "").replace("/speed", "/accel")
        if accel in accelerations:
            guess.setDerivative(accel, osim.Vector(list(map(float, values))))
    guess.write(str(path))
    return path


def solution_dict(solution: osim.MocoSolution, names: dict) -> dict:
    """A Moco solution in the layout of our solution .json (our names)."""
    time_s = solution.getTimeMat()
    states, controls = set(solution.getStateNames()), set(solution.getControlNames())
    out = {"time": np.asarray(time_s).tolist(), "states": {}, "controls": {}}
    for ours, theirs in names.items():
        if theirs in states:
            out["states"][ours] = np.asarray(solution.getStateMat(theirs)).tolist()
        elif theirs in controls:
            out["controls"][ours] = np.asarray(solution.getControlMat(theirs)).tolist()
    return out


def main(request_path: str, result_path: str) -> int:
    req = json.loads(Path(request_path).read_text())
    out_dir = Path(req["out_dir"])
    out_dir.mkdir(parents=True, exist_ok=True)
    osim.Logger.removeFileSink()            # Moco's log is this process's output (WORK/moco.log)
    start = time.perf_counter()
    study, solver, names = build_study(req)
    guess = write_guess(solver, names, req["guess"], out_dir / "moco_guess.sto")
    solver.setGuessFile(str(guess))
    setup = time.perf_counter() - start
    start = time.perf_counter()
    solution = study.solve()
    wall = time.perf_counter() - start
    success = bool(solution.success())
    solution.unseal()
    sto = out_dir / "moco_solution.sto"
    solution.write(str(sto))
    json_path = out_dir / "moco_solution.json"
    json_path.write_text(json.dumps(solution_dict(solution, names)))
    result = {
        "setup_time_s": setup, "solve_wall_time_s": wall, "total_wall_time_s": setup + wall,
        "solver_duration_s": float(solution.getSolverDuration()),
        "iterations": int(solution.getNumIterations()), "status": solution.getStatus(),
        "success": success, "objective": float(solution.getObjective()),
        "duration_s": float(solution.getFinalTime() - solution.getInitialTime()),
        "solution_sto": str(sto), "solution_json": str(json_path), "guess_sto": str(guess),
        "threads": int(req["threads"]), "opensim_version": osim.__version__,
    }
    Path(result_path).write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
