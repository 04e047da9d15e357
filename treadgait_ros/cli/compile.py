"""`treadgait compile`: compile a model's gait problems to C now, so that every later process
evaluates them compiled (collocation.compiled_functions).

    treadgait compile [--config YAML] [--model FILE] [--edits YAML] [--split-belts] [--grades] [--transitions]
                      [--jobs N]

Builds the problems that `predict` and the planner solve with these settings (predictive on
both surfaces; tracking too when a start begins there; the split-belt problem with
--split-belts, the graded ones with --grades, the speed transitions' with --transitions; every
transition of one model and settings shares that code) and compiles each one's cache entry that
has no compiled library yet, in the foreground, printing each as it goes. Without a C compiler
it says so and exits 1; the solvers then run on CasADi's virtual machine.
"""
from __future__ import annotations

import argparse
import os
import time

from treadgait_ros.cli.arguments import EDITS_HELP
from treadgait_ros.collocation import compiled_functions
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.gait_strategy import origin
from treadgait_ros.problems.gait_transition import shared_transition_problem
from treadgait_ros.problems.surface import ProblemKind, SurfaceKind


def add_parser(subparsers) -> None:
    """Register `compile`."""
    p = subparsers.add_parser("compile", help="compile a model's gait problems to C (once per machine)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default=None, help="settings YAML (default config/gait.yaml)")
    p.add_argument("--model", default=None, help="OpenSim model (default: bundled 2D_gait.osim)")
    p.add_argument("--edits", action="append", default=None, help=EDITS_HELP)
    p.add_argument("--split-belts", action="store_true", help="the split-belt problem too")
    p.add_argument("--grades", action="store_true", help="the graded problems too (--incline, incline_cmd)")
    p.add_argument("--transitions", action="store_true",
                   help="the speed-transition problem too (treadgait transition, ramps the planner plays)")
    p.add_argument("--jobs", type=int, default=None, help="compiler processes at once (default: one a core)")
    p.set_defaults(func=run)


def run(args) -> int:
    """Build, then compile every entry without a library; 1 when one could not be compiled."""
    os.environ[compiled_functions.COMPILE_ENV] = "off"   # building must not start background compiles
    service = GaitService.from_files(args.config, args.model, args.edits)
    settings = service.settings
    kinds = [ProblemKind.PREDICTIVE]
    if any(origin(s) == "tracking" for s in (*settings.starts, *settings.warm_starts)):
        kinds.append(ProblemKind.TRACKING)
    problems = {f"{kind} {surface}": (kind, surface, False, False) for kind in kinds for surface in SurfaceKind}
    if args.split_belts:
        problems["predictive split belts"] = (ProblemKind.PREDICTIVE, SurfaceKind.TREADMILL, True, False)
    if args.grades:
        problems.update({f"{kind} {surface} graded": (kind, surface, False, True) for kind in kinds
                         for surface in SurfaceKind})
    nlps = {label: service.predictor.problem(*key).transcription.nlp for label, key in problems.items()}
    if args.transitions:
        nlps["transition"] = shared_transition_problem(service.predictor).transcription.nlp
    failed, todo = 0, {}
    for label, nlp in nlps.items():
        if nlp.entry is None:
            print(f"[compile] {label}: the function cache is off ({compiled_functions.CACHE_OFF_HINT})")
            failed = 1
        elif (nlp.entry / compiled_functions.LIBRARY).is_file():
            print(f"[compile] {label}: already compiled ({nlp.entry.name})")
        else:
            todo.setdefault(nlp.entry, []).append(label)
    if not todo:
        return failed
    names = "; ".join(f"{', '.join(labels)} ({entry.name})" for entry, labels in todo.items())
    print(f"[compile] compiling {names} ...", flush=True)
    start = time.perf_counter()
    errors = compiled_functions.compile_entries(list(todo), args.jobs)
    for labels, error in zip(todo.values(), errors):
        print(f"[compile] {', '.join(labels)}: " + (str(error) if error else "done"))
        failed = failed or int(error is not None)
    print(f"[compile] {time.perf_counter() - start:.1f} s", flush=True)
    return failed
