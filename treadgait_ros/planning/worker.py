"""The planner's solver thread: solves one checked treadmill surface at a time through a
GaitService (planning.gait_service), the one it was last given by use().

Requests coalesce: a new command replaces the pending one (only the latest command is solved
next), and it waits `settle` s without a newer command before it starts (a ramp of commands is
not solved step by step). It starts once the command has been seen again (confirm()) after
those `settle` s, or after UNCONFIRMED_SETTLES x `settle` s without another command (a command
sent once). The repeat guards against a stall of the node that feeds the worker: commands
queued behind the stall would replace the pending one (seen: a mid-ramp command, 1.5 m/s, held
for 0.5 s while the node handled nothing and was solved in place of 1.8 m/s). Kept requests
(service calls) are never replaced and go first. Each
solve is warm-started from the nearest cached solution (none: the strategy's cold starts); a
converged one is cached. Results, failures and progress go to callbacks, called from the thread.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, replace

from treadgait_ros.collocation import Solution
from treadgait_ros.errors import TreadgaitError
from treadgait_ros.planning.cache import surface_key
from treadgait_ros.planning.plan import GaitPlan
from treadgait_ros.problems.gait_transition import SpeedRamp, predict_transition
from treadgait_ros.problems.surface import Surface, SurfaceKind

UNCONFIRMED_SETTLES = 3   # a command never seen again starts after this many settle times


@dataclass(frozen=True)
class Progress:
    """What the worker does: state 'idle' | 'waiting' | 'solving'; the speed [m/s] being solved
    (or waited for), stage (the predictor's stage label: cold, 'predictive reference_limited_memory:
    limited-memory', ...), iteration, objective, infeasibility, seconds since the solve started,
    speed of the warm start (None: cold)."""

    state: str = "idle"
    speed: float | None = None
    stage: str = ""
    iteration: int = 0
    objective: float = float("nan")
    infeasibility: float = float("nan")
    elapsed_s: float = 0.0
    guess_speed: float | None = None
    surface: Surface | None = None   # the whole surface being solved (or waited for)


class SolveWorker:
    """Thread that solves requested belt speeds; call start(), request(), stop()."""

    def __init__(self, service, on_plan, on_failure, on_progress=None, on_transition=None):
        """service: a GaitService (predict, plan, cache); on_plan(GaitPlan), on_failure(Surface
        or SpeedRamp, message), on_progress(Progress), on_transition(SpeedRamp, measures) once
        a requested transition is solved and cached."""
        self.service = service
        self.on_plan, self.on_failure, self.on_progress = on_plan, on_failure, on_progress
        self.on_transition = on_transition
        self._transitions: list[SpeedRamp] = []   # solved when nothing else waits
        self._resumes: dict[SpeedRamp, Solution] = {}   # the last iterate of each stopped transition solve
        self._lock = threading.Condition()
        self._command: tuple[Surface, float, float] | None = None   # (surface, due, settle [s])
        self._confirmed = -1.0   # monotonic time the pending command was last seen again
        self._kept: list[Surface] = []
        self._stopping = False
        self._progress = Progress()
        self._started = 0.0
        self._thread = threading.Thread(target=self._run, name="gait-solver", daemon=True)

    def start(self) -> None:
        """Start the solver thread."""
        self._thread.start()

    @property
    def progress(self) -> Progress:
        """A snapshot of what the worker is doing."""
        with self._lock:
            return self._progress

    def use(self, service) -> None:
        """Solve with this GaitService from the next solve on (a running solve ends as it began)."""
        with self._lock:
            self.service = service

    def request(self, surface: Surface, *, settle: float = 0.0, keep: bool = False) -> None:
        """Solve a checked surface: as the latest command (replacing a pending one, after
        `settle` s) or, with keep, as a request that is never replaced."""
        with self._lock:
            if keep:
                self._kept.append(surface)
            else:
                self._command = (surface, time.monotonic() + settle, settle)
                self._confirmed = -1.0
            self._lock.notify_all()

    def confirm(self, surface) -> None:
        """A command of this surface (or tied level speed [m/s]) was seen again: if it is the
        pending one (to the cache's resolution), it may start once its settle time has passed,
        and it is solved at this latest value (a ramp's last commands differ from its end by
        less than the resolution: 1.199992 m/s stood for 1.2 in the cache and the GaitSolution's
        recomputed measures)."""
        with self._lock:
            if self._command is not None and surface_key(self._command[0]) == surface_key(surface):
                if isinstance(surface, Surface):
                    self._command = (surface, *self._command[1:])
                self._confirmed = time.monotonic()
                self._lock.notify_all()

    def request_transition(self, ramp: SpeedRamp) -> None:
        """Solve the transition of a ramp between two cached tied gaits, when nothing else waits;
        a gait requested meanwhile stops it, and its solve goes on from its last iterate after that."""
        with self._lock:
            if ramp not in self._transitions:
                self._transitions.append(ramp)
                self._lock.notify_all()

    def cancel_command(self) -> None:
        """Forget the pending command (it was answered otherwise, e.g. from the cache)."""
        with self._lock:
            self._command = None

    def stop(self, timeout: float = 30.0) -> bool:
        """Stop: pending requests are dropped and a running solve ends at its next iteration.
        True when the thread has ended within timeout s."""
        with self._lock:
            self._stopping = True
            self._lock.notify_all()
        if self._thread.is_alive():
            self._thread.join(timeout)
        return not self._thread.is_alive()

    def _next(self) -> Surface | SpeedRamp | None:
        """Wait for the next surface (or transition) to solve (None: stopping)."""
        with self._lock:
            while not self._stopping:
                if self._kept:
                    return self._kept.pop(0)
                if self._command is not None:
                    surface, due, settle = self._command
                    now = time.monotonic()
                    latest = due + (UNCONFIRMED_SETTLES - 1) * settle
                    if now >= due and (self._confirmed >= due or now >= latest):
                        self._command = None
                        return surface
                    wait = (due if now < due else latest) - now
                    self._set(Progress("waiting", surface.speed, surface=surface))
                    self._lock.wait(wait)
                elif self._transitions:
                    return self._transitions.pop(0)
                else:
                    self._set(Progress())
                    self._lock.wait()
            return None

    def _set(self, progress: Progress) -> None:
        """Store (caller holds the lock) and report a progress snapshot."""
        changed = progress != self._progress
        self._progress = progress
        if changed and self.on_progress:
            self.on_progress(progress)

    def _run(self) -> None:
        while (surface := self._next()) is not None:
            with self._lock:
                service = self.service
            if isinstance(surface, SpeedRamp):
                self._run_transition(service, surface)
                continue
            try:
                plan, error = self._solve(service, surface), None
            except TreadgaitError as err:
                plan, error = None, str(err)
            except Exception as err:  # noqa: BLE001 - a solver fault must not end the planner
                plan, error = None, f"{type(err).__name__}: {err}"
            with self._lock:   # the solve is over before its gait plays or its failure is told
                self._set(Progress())
            if error is not None:
                self.on_failure(surface, error)
                continue
            if self._stopping:
                return
            if plan.converged:
                try:
                    service.cache.put(surface, plan.half, plan.measures)
                    unsaved = None
                except OSError as err:   # e.g. a full disk: the gait still plays
                    unsaved = f"solved, but not cached: {err}"
                self.on_plan(plan)
                if unsaved:
                    self.on_failure(surface, unsaved)
            else:
                self.on_failure(surface, f"solver did not converge ({plan.measures['status']}, "
                                       f"{plan.measures['iterations']} iterations); not cached")

    def _run_transition(self, service, ramp: SpeedRamp) -> None:
        """Solve and cache one transition between the cached gaits of its ramp's two speeds."""
        plans = [service.cached(Surface(SurfaceKind.TREADMILL, v, grade_deg=ramp.grade_deg)) for v in (ramp.start, ramp.end)]
        if None in plans:
            self.on_failure(ramp, "a transition needs both gaits cached")
            return
        with self._lock:
            self._started = time.monotonic()
            self._set(Progress("solving", ramp.end, "transition", guess_speed=ramp.start,
                               surface=Surface(SurfaceKind.TREADMILL, ramp.end)))

        preempted = []

        def report(stage, info):
            with self._lock:
                self._set(replace(self._progress, stage=f"transition: {stage}", iteration=info.iteration,
                                  objective=info.objective, infeasibility=info.infeasibility,
                                  elapsed_s=time.monotonic() - self._started))
                if self._command is not None or self._kept:
                    preempted.append(True)   # a gait is wanted: it goes first
                return self._stopping or bool(preempted)

        result = None
        try:
            result = predict_transition(service.predictor, ramp, plans[0], plans[1], report,
                                        resume=self._resumes.pop(ramp, None))
            error = None if result.measures["converged"] else f"did not converge ({result.measures['status']})"
            if error is None:
                service.cache.put_transition(ramp, result.solution, result.measures)
        except (TreadgaitError, OSError) as err:
            error = str(err)
        with self._lock:
            self._set(Progress())
            if preempted and not self._stopping and ramp not in self._transitions:
                # solved again once nothing else waits, going on from where it stopped
                self._transitions.insert(0, ramp)
                if result is not None:
                    self._resumes[ramp] = result.solution
        if self._stopping or preempted:
            return
        if error is not None:
            self.on_failure(ramp, f"transition: {error}")
        elif self.on_transition:
            self.on_transition(ramp, result.measures)

    def _solve(self, service, surface: Surface) -> GaitPlan | None:
        """One prediction, warm-started from the nearest cached solution (none: cold, by the
        strategy's starts); None if stopped meanwhile."""
        guess = service.cache.nearest(surface)
        guess_speed = guess.speed if guess is not None else None
        with self._lock:
            self._started = time.monotonic()
            self._set(Progress("solving", surface.speed, "cold" if guess is None else "predictive",
                               guess_speed=guess_speed, surface=surface))

        def report(stage, info):
            with self._lock:
                self._set(replace(self._progress, stage=stage, iteration=info.iteration,
                                  objective=info.objective, infeasibility=info.infeasibility,
                                  elapsed_s=time.monotonic() - self._started))
                return self._stopping

        # the predictor's strategy, cold or warm; a stop ends each remaining IPOPT run at once
        result = service.predict(surface, guess.half if guess is not None else None, report)
        return None if self._stopping else service.plan(result)
