"""How every gait prediction looks for its optimum: several starts, each a short chain of IPOPT
phases, and the lowest converged objective kept, with the evidence of how hard it looked.

A start names where it begins (its origin) and how it descends (config/gait.yaml, `strategy`):
- origins: `reference` (the reference motion as it is, no solve), `tracking` (the tracking
  solution of the reference), `perturbed` (the reference with each joint angle offset by a
  seeded random smooth curve: the k-th perturbed start of a list draws from seed + k), `guess`
  (the given guess: --guess, the planner's neighbour);
- `<origin>`: IPOPT with the exact Hessian from there;
- `<origin>_limited_memory`: first IPOPT with a limited-memory Hessian for at most
  `limited_memory_iterations`, then the exact Hessian from its primal-dual point (a polish: it
  accepts a KKT point in 0 iterations, and says so when it is not one).
At 50 Radau intervals (2026-12-16) the limited-memory descent from the reference, capped at 150
iterations, then polished with mu_init 1e-7, reached 0.00417 / 0.0137 / 0.0322 at 0.7 / 1.2 /
1.8 m/s, where the exact descent from the tracking solution ended at 0.0415 / 0.0376 / 0.0535.
With `coarse_intervals` set, a cold start's origin and phases are solved on that coarser mesh
and the start ends with one more exact phase on the full mesh (`refine`): the coarse optimum
interpolated, the barrier parameter first at `refine_mu_init`. From 20 onto 50 intervals this
takes a fifth of the time and ends 0.5-4.7 % cheaper (config/gait.yaml).
Nothing is random but the perturbed starts, and those are seeded: the same inputs and seed give
the same answer.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from treadgait_ros.collocation import Solution, SolverOptions
from treadgait_ros.collocation.stall_watch import STALLED, Stall, StallWatch
from treadgait_ros.errors import InputError

ORIGINS = ("reference", "tracking", "perturbed", "guess")
LIMITED_MEMORY_SUFFIX = "_limited_memory"
START_KINDS = tuple(o + d for o in ORIGINS for d in ("", LIMITED_MEMORY_SUFFIX))
COLD_ORIGINS = ("reference", "tracking", "perturbed")
LIMITED_MEMORY = {"hessian_approximation": "limited-memory"}
NEAR_START = {option: 1e-9 for option in ("bound_push", "bound_frac", "slack_bound_push", "slack_bound_frac")}


@dataclass
class StartOutcome:
    """One start: its name, the solution of its last phase (iterations and solve time summed
    over its phases), its phases' (name, status, iterations, IPOPT runs of an exact finish or
    None) and, for a perturbed start, the seed it drew from."""

    start: str
    solution: Solution
    phases: list
    seed: int | None = None
    coarse: Solution | None = None   # a two-level start's coarse optimum (two_level_descend)

    def run_phase(self, phase: str, problem, surface, start: Solution, options: SolverOptions,
                  report, stall: Stall | None = None) -> Solution:
        """Solve `problem` from `start` as this start's next phase; its solution becomes this
        start's, with the iterations and solve time of all phases so far. stall: the phase also
        stops when it stalls (StallWatch), its status then STALLED."""
        before = (sum(p[2] for p in self.phases),
                  self.solution.solve_time_s if self.phases else 0.0)
        callback = report(f"predictive {self.start}: {phase}")
        watch = None if stall is None else StallWatch(callback, *stall)
        solution = problem.solve(surface, start, options, callback if watch is None else watch)
        if watch is not None and watch.fired is not None:
            solution.status = STALLED
        self.phases.append((phase, solution.status, int(solution.iterations), solution.meta.get("hessian_phases")))
        solution.iterations = int(before[0] + solution.iterations)
        solution.solve_time_s = float(before[1] + solution.solve_time_s)
        self.solution = solution
        return solution

    def summary(self) -> dict:
        """JSON-ready facts of this start."""
        s = self.solution
        return {"start": self.start, "converged": bool(s.success), "status": s.status,
                "objective": float(s.objective), "iterations": int(s.iterations),
                "solve_time_s": float(s.solve_time_s), "step_time_s": float(s.duration),
                "phases": phase_summaries(self.phases),
                **({} if self.seed is None else {"seed": self.seed})}


def phase_summaries(phases: list) -> list[dict]:
    """JSON-ready phases: name, status, iterations and, for a phase finished with the exact
    Hessian, its IPOPT runs (`hessian_phases`: SolverOptions.exact_finish_tol)."""
    return [{"phase": p, "status": st, "iterations": it, **({"hessian_phases": runs} if runs else {})}
            for p, st, it, runs in phases]


def origin(start: str) -> str:
    """Where a start begins: 'reference', 'tracking' or 'guess'."""
    return start[:-len(LIMITED_MEMORY_SUFFIX)] if start.endswith(LIMITED_MEMORY_SUFFIX) else start


def check_starts(starts, what: str = "strategy.starts", origins=ORIGINS) -> tuple[str, ...]:
    """The start names if each is known, begins at one of `origins`, and there is at least
    one; else InputError naming the offending start."""
    starts = tuple(str(s) for s in starts)
    if not starts:
        raise InputError(f"{what} must name at least one start")
    for s in starts:
        if s not in START_KINDS:
            raise InputError(f"{what}: unknown start {s!r}; known: {', '.join(START_KINDS)}")
        if origin(s) not in origins:
            raise InputError(f"{what}: start {s!r} begins at {origin(s)!r}, which this list "
                             f"cannot have (it can begin at: {', '.join(origins)})")
    return starts


def first_starts(starts: tuple[str, ...], count) -> tuple[str, ...]:
    """The first `count` starts (`predict --starts N`); InputError naming a bad count."""
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or \
            not 1 <= count <= len(starts):
        raise InputError(f"--starts must be an integer from 1 to {len(starts)} "
                         f"(the starts {', '.join(starts)}), got {count!r}")
    return starts[:count]


def barrier_from(options: SolverOptions, mu_init: float) -> SolverOptions:
    """The options with IPOPT's first barrier parameter at mu_init."""
    return replace(options, extra={**options.extra, "mu_init": float(mu_init)})


def near_start(options: SolverOptions, mu_init: float) -> SolverOptions:
    """Options that keep a start without multipliers that fit (another problem's optimum: of
    another mesh, model edit or layout, or the tied stride of a split-belt problem) near where
    it is: IPOPT's bound and slack pushes at 1e-9 (defaults 1e-2) and the first barrier
    parameter at mu_init (config/gait.yaml, polish_mu_init; the measurements behind it are in
    that file's warm_starts comment)."""
    return barrier_from(replace(options, extra={**options.extra, **NEAR_START}), mu_init)


def descend(problem, surface, start: Solution, name: str, options: SolverOptions,
            report, limited_memory_iterations: int, polish_mu_init: float,
            stall: Stall | None = None) -> StartOutcome:
    """Run one start's phases from `start` (already in the prediction's frame). The
    limited-memory phase stops after limited_memory_iterations; the exact phase starts from
    its primal-dual point whether or not it converged (at 1.8 m/s, 50 intervals: from an
    iterate stopped at 1500 iterations, 20 exact iterations to 0.0346 with its multipliers,
    105 to 0.0567 without), with the barrier parameter at polish_mu_init, as is every exact
    phase that starts from a primal-dual point of this NLP (a neighbour's time-scaled optimum
    with its multipliers: gait_prediction.to_surface). At 1.2 m/s, 50
    intervals, from one limited-memory point (2026-12-16), the polish reached 0.0363 with
    mu_init 1e-4, 0.01621 with 1e-6 (74 iterations), 0.01370 with 1e-7 (160) and 0.01371 with
    1e-8 (272): a small barrier keeps the descent in the limited-memory phase's basin.
    stall: the exact phase also stops when it stalls (run_phase);
    None: it runs until IPOPT stops it."""
    outcome = StartOutcome(name, start, [])
    if name.endswith(LIMITED_MEMORY_SUFFIX):
        lm = replace(options, max_iter=int(limited_memory_iterations),
                     extra={**options.extra, **LIMITED_MEMORY})
        outcome.run_phase("limited-memory", problem, surface, start, lm, report)
    exact = options
    if problem.transcription.warm_multipliers(outcome.solution) is not None:
        exact = barrier_from(options, polish_mu_init)
    outcome.run_phase("exact Hessian", problem, surface, outcome.solution, exact, report, stall)
    return outcome


def coarse_corrected(fine: Solution, before: Solution, after: Solution) -> Solution:
    """`fine` plus the change from `before` to `after`, two solutions on a coarser mesh (a
    coarse guess and the coarse optimum found from it): each series' change sampled at fine's
    normalized times and added, the duration changed by as much; fine's multipliers and meta
    kept (its primal-dual point moved, not replaced)."""
    out = fine.interpolate(fine.time)
    tau = (fine.time - fine.time[0]) / fine.duration
    moved, start = after.at_normalized_time(tau), before.at_normalized_time(tau)
    for group in (out.states, out.controls, out.derivatives):
        for name in group:
            if name in moved and name in start:
                group[name] = group[name] + moved[name] - start[name]
    out.time = fine.time[0] + tau * (fine.duration + after.duration - before.duration)
    return out


def two_level_descend(problem, coarse_problem, surface, start: Solution, coarse_start: Solution,
                      name: str, options: SolverOptions, report, polish_mu_init: float) -> StartOutcome:
    """A warm start in two levels: `coarse_start` (the guess's optimum on coarse_problem's mesh,
    with its multipliers, moved like `start`) descends on the coarse mesh first; its change is
    added to `start` (coarse_corrected), whose exact descent on the full mesh then meets the
    bounds the new speed activates already met (the full-mesh descent alone crawls, one bound
    an iteration: README, known limits). Both phases from primal-dual points, at polish_mu_init.
    The outcome keeps the coarse optimum (`coarse`: the coarse counterpart of the result);
    when the coarse descent fails, `start` descends as it is."""
    exact = barrier_from(options, polish_mu_init)
    outcome = StartOutcome(name, coarse_start, [])
    intervals = len(coarse_problem.transcription.h)
    outcome.coarse = outcome.run_phase(f"coarse warm ({intervals} intervals)", coarse_problem, surface,
                                       coarse_start, exact, report)
    corrected = coarse_corrected(start, coarse_start, outcome.coarse) if outcome.coarse.success else start
    outcome.run_phase("exact Hessian", problem, surface, corrected, exact, report)
    return outcome


def refine(outcome: StartOutcome, problem, surface, options: SolverOptions, mu_init: float,
           report) -> Solution:
    """A start's last solution, solved on a coarser mesh, carried onto `problem`'s mesh: the
    exact descent from it interpolated there (no multipliers carry over a mesh change), the
    barrier parameter first at mu_init, as the start's last phase. At 50 intervals from 20
    (2026-12-18), mu_init 1e-8: 11 / 25 / 15 iterations at 0.7 / 1.2 / 1.8 m/s, to optima
    4.7 / 1.7 / 0.5 % cheaper than the same start's directly on 50 intervals."""
    intervals = len(problem.transcription.h)
    exact = barrier_from(options, mu_init)
    return outcome.run_phase(f"refined to {intervals} intervals", problem, surface, outcome.solution,
                             exact, report)


def converged(outcomes: list[StartOutcome]) -> list[StartOutcome]:
    """The starts that converged to a finite objective."""
    return [o for o in outcomes if o.solution.success and np.isfinite(o.solution.objective)]


def choose(outcomes: list[StartOutcome]) -> StartOutcome:
    """The converged start of lowest objective (the first start when none converged)."""
    done = converged(outcomes)
    return min(done, key=lambda o: o.solution.objective) if done else outcomes[0]
