"""Cost of one dynamics-residual evaluation and of its Jacobian, beside OpenSim's inverse dynamics.

    .venv/bin/python -m benchmarks.bench_model_eval [--model FILE] [--states N] [--repeats R]

Ours: model.dynamics_residual (CasADi SX virtual machine, no code generation) and the
Jacobian of the residual with respect to (q, qd, qdd, a, ft, u), at N random states.
OpenSim: InverseDynamicsSolver.solve at the same states, in its own process (.venv-opensim),
forces off (gravity only), so it does less work than our residual (no muscles or contacts).
Ours is timed per Python call (one state) and per state inside one `.map(N)` call (what a
collocation NLP does); OpenSim's time includes setting the state from Python (10
Coordinate.setValue / setSpeedValue) and one solve.  Also timed: the transforms of every
link that the planner publishes on /tf per playback sample (visualization.body_transforms).
Prints mean wall time per state [us] and the ratios.
"""
from __future__ import annotations

import argparse
import time

import casadi as ca
import numpy as np

from treadgait_ros.models import GAIT_MODEL, load_model
from treadgait_ros.models.model import FUNCTION_OPTIONS
from treadgait_ros.oracle.compare import load_settings, sample_states
from treadgait_ros.oracle.runner import run_opensim
from treadgait_ros.visualization import body_transforms


def _seconds_per_call(function, args_per_state, repeats: int) -> float:
    start = time.perf_counter()
    for _ in range(repeats):
        for args in args_per_state:
            function(*args)
    return (time.perf_counter() - start) / (repeats * len(args_per_state))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default=str(GAIT_MODEL))
    parser.add_argument("--states", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args(argv)
    model = load_model(args.model)
    s = sample_states(model, args.states, 0, load_settings())
    u = np.zeros(model.n_actuators)
    ft = s["ft"][:, list(model.compliant)]
    states = [(s["q"][k], s["qd"][k], s["qdd"][k], s["a"][k], ft[k], u, s["belt_velocity"][k])
              for k in range(args.states)]

    residual = model.dynamics_residual
    x = [ca.SX.sym(residual.name_in(i), residual.sparsity_in(i)) for i in range(residual.n_in())]
    inputs = ca.vertcat(*x[:6])
    jac = ca.Function("residual_jacobian", x, [ca.jacobian(residual(*x), inputs)], FUNCTION_OPTIONS)
    t_res = _seconds_per_call(residual, states, args.repeats)
    t_jac = _seconds_per_call(jac, states, args.repeats)
    stacked = [np.array([st[i] for st in states]).T for i in range(7)]
    n = args.states
    t_res_map = _seconds_per_call(residual.map(n), [stacked], args.repeats) / n
    t_jac_map = _seconds_per_call(jac.map(n), [stacked], args.repeats) / n
    t_tf = _seconds_per_call(lambda q: body_transforms(model, q), [st[:1] for st in states], args.repeats)
    ref = run_opensim(args.model, model.coordinate_names, model.muscle_names, model.contact_names,
                      ["inverse_dynamics_seconds"], s["q"], s["qd"], s["qdd"],
                      timing_repeats=args.repeats)
    t_os = float(ref["inverse_dynamics_seconds"])
    print(f"model {model.name}: {model.nq} coordinates, {model.n_muscles} muscles, "
          f"{model.n_contacts} contacts; {args.states} states x {args.repeats} repeats")
    shape = f"{jac.size_out(0)[0]}x{jac.size_out(0)[1]}, nnz {jac.sparsity_out(0).nnz()}"
    rows = [("residual, one call per state", t_res), ("residual, in map(N)", t_res_map),
            (f"Jacobian ({shape}), one call", t_jac), ("Jacobian, in map(N)", t_jac_map),
            ("/tf of every link (body_transforms)", t_tf)]
    print(f"  {'OpenSim inverse dynamics':44s} {t_os * 1e6:9.1f} us")
    for label, t in rows:
        print(f"  {label:44s} {t * 1e6:9.1f} us   ratio to OpenSim ID {t / t_os:7.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
