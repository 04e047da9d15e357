"""A sweep's cases as Ray tasks: embedded local Ray (N workers here) or a cluster (--address).

Network: local Ray listens on 127.0.0.1 only (node IP 127.0.0.1, no dashboard, and Ray's
single-machine mode, RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0, so that it does not swap 127.0.0.1
for the machine's address); usage-stats telemetry is off (RAY_USAGE_STATS_ENABLED=0) in the
driver and every worker. Workers run one evaluation thread each (TREADGAIT_THREADS=1).

Scheduling: the driver keeps at most `workers` tasks in flight and submits a case once the case
it warm-starts from has completed (sweeps.chains), roots first. Failures: a task that returns
an error or a non-converged solve (application failure) and a task whose worker died or ran out
of memory (system failure; Ray's own retries are off, so the driver sees the reason) are each
recorded with their reason and tried once more (a failed warm start again cold); the other cases
go on. Each completed case is written (case folder, then the table) before the next is handled.
"""
from __future__ import annotations

import json
import os
import socket
import time
from dataclasses import dataclass, field
from urllib.parse import urlparse

from treadgait_ros.errors import InputError
from treadgait_ros.sweeps.case_solver import solve_case
from treadgait_ros.sweeps.case_store import FAILED, FINISHED, CaseStore
from treadgait_ros.sweeps.chains import parents, subtree_sizes
from treadgait_ros.sweeps.progress import SweepProgress
from treadgait_ros.sweeps.results_table import write_table
from treadgait_ros.sweeps.sweep_config import SweepCase

LOOPBACK = "127.0.0.1"
WORKER_ENV = {"TREADGAIT_THREADS": "1", "RAY_USAGE_STATS_ENABLED": "0"}
ATTEMPTS = 2   # a case is tried at most twice


@dataclass
class SweepOutcome:
    """What a run did: cases solved now, skipped (finished before), failed, retried; wall s."""

    solved: list = field(default_factory=list)
    skipped: list = field(default_factory=list)
    failed: list = field(default_factory=list)
    retried: list = field(default_factory=list)
    wall_s: float = 0.0


def _is_loopback(address: str) -> bool:
    host = urlparse(address if "://" in address else f"ray://{address}").hostname or ""
    return host in ("127.0.0.1", "localhost", "::1")


def start_ray(address: str | None, workers: int | None):
    """Connect to the cluster at `address`, or start local Ray with `workers` CPUs on loopback;
    the ray module. Telemetry off before Ray is imported."""
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    if address is None or _is_loopback(address):
        os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"   # single machine: keep 127.0.0.1
    import ray

    common = {"runtime_env": {"env_vars": WORKER_ENV}, "log_to_driver": False,
              "logging_level": "WARNING", "ignore_reinit_error": False}
    if address is None:
        ray.init(num_cpus=workers, _node_ip_address=LOOPBACK, include_dashboard=False, **common)
    else:
        _check_answers(address)
        try:
            ray.init(address=address, **common)
        except ConnectionError as err:
            raise InputError(f"--address {address}: no Ray cluster answers there ({err})") from None
    return ray


def _check_answers(address: str, timeout_s: float = 5.0) -> None:
    """InputError unless something accepts a TCP connection at address (host:port of a Ray
    head's GCS); ray.init would otherwise wait minutes for a head that is not there."""
    parsed = urlparse(address if "://" in address else f"ray://{address}")
    if parsed.scheme == "ray" and parsed.hostname and parsed.port:
        try:
            socket.create_connection((parsed.hostname, parsed.port), timeout=timeout_s).close()
        except OSError as err:
            raise InputError(f"--address {address}: no Ray cluster answers there ({err.strerror or err})") from None


def _outcome(answer: dict) -> str:
    if answer.get("error"):
        return f"error: {answer['error']}"
    m = answer["measures"]
    return "converged" if m["converged"] else f"not converged: {m['status']}"


def run_sweep(store: CaseStore, workers: int | None = None, address: str | None = None,
              stream=None) -> SweepOutcome:
    """Solve every case of store.plan not finished in store (see the module docstring)."""
    plan, outcome, started = store.plan, SweepOutcome(), time.monotonic()
    parent = parents(plan)
    size = subtree_sizes(parent)
    records = {c: store.finished(c) for c in plan.cases}
    outcome.skipped = [c for c in plan.cases if records[c] is not None]
    todo = [c for c in plan.cases if records[c] is None]
    if not todo:
        outcome.wall_s = time.monotonic() - started
        return outcome
    for case in todo:
        records[case] = None
    ray = start_ray(address, workers)
    try:
        limit = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        remote = ray.remote(solve_case).options(num_cpus=1, max_retries=0, retry_exceptions=False)
        progress = SweepProgress(len(todo), limit, stream)
        attempts: dict[SweepCase, list] = {c: [] for c in todo}
        cold_retry: set = set()
        waiting = sorted(todo, key=lambda c: (-size[c], plan.cases.index(c)))
        inflight: dict = {}

        def guess_of(case):
            up = parent[case]
            if up is None or case in cold_retry or records.get(up) is None or records[up]["status"] != FINISHED:
                return None
            return up

        def submit(case):
            up = guess_of(case)
            folder = store.prepare(case)
            n = len(attempts[case]) + 1
            task = {"parameters": plan.parameters, "edits": case.edit.edits.as_dict(), "surface": str(case.surface),
                    "speed": case.speed, "attempt": n, "attempt_file": str(folder / f"attempt_{n}.json"),
                    "guess_case": store.keys[up] if up else None,
                    "guess_text": (store.folder(up) / "half_cycle.json").read_text(encoding="utf-8") if up else None}
            inflight[remote.remote(task)] = (case, up, n)
            progress.event(f"started {case.edit.name} {case.surface} {case.speed:g} m/s"
                           f"{f' from {up.speed:g} m/s' if up else ' cold'} (attempt {n})", running=1)

        def ready(case):
            up = parent[case]
            return up is None or case in cold_retry or (up not in attempts) or records[up] is not None

        while waiting or inflight:
            for case in [c for c in waiting if ready(c)]:
                if len(inflight) >= limit:
                    break
                waiting.remove(case)
                submit(case)
            if not inflight:
                raise RuntimeError("sweep scheduling stalled")   # cannot happen: roots are always ready
            done, _ = ray.wait(list(inflight), num_returns=1, timeout=2.0)
            for ref in done:
                case, up, n = inflight.pop(ref)
                try:
                    answer = ray.get(ref)
                except ray.exceptions.RayError as err:   # worker died, out of memory, node lost
                    first = str(err).strip().splitlines()[0] if str(err).strip() else ""
                    answer = {"error": None, "system": f"{type(err).__name__}: {first}", "files": {}, "measures": None,
                              **_attempt_facts(store.folder(case) / f"attempt_{n}.json")}
                text = f"worker failure: {answer['system']}" if answer.get("system") else _outcome(answer)
                attempts[case].append({"attempt": n, "guess": store.keys[up] if up else None, "outcome": text,
                                       "pid": answer.get("pid"), "host": answer.get("host"),
                                       "wall_s": answer.get("wall_s"),
                                       **({"traceback": answer["traceback"]} if answer.get("traceback") else {})})
                label = f"{case.edit.name} {case.surface} {case.speed:g} m/s"
                if text != "converged" and len(attempts[case]) < ATTEMPTS:
                    if up is not None and not answer.get("system"):
                        cold_retry.add(case)
                    outcome.retried.append(case)
                    waiting.insert(0, case)
                    progress.event(f"{label}: {text}; retrying", running=-1)
                    continue
                status = FINISHED if text == "converged" else FAILED
                record = {"case": store.keys[case], "edit": case.edit.name, "edits": case.edit.edits.as_dict(),
                          "surface": str(case.surface), "speed_mps": case.speed, "status": status,
                          "guess": store.keys[up] if up else None,
                          "guess_file": store.relative(store.folder(up) / "half_cycle.json") if up else None,
                          "reason": None if status == FINISHED else text, "attempts": attempts[case],
                          "wall_s": answer.get("wall_s"),
                          "measures": _json_safe(answer["measures"]) if answer.get("measures") else None}
                store.write(case, answer.get("files") or {}, record)
                records[case] = record
                write_table(store.out, [records[c] for c in plan.cases if records[c] is not None])
                (outcome.solved if status == FINISHED else outcome.failed).append(case)
                m = answer.get("measures") or {}
                progress.event(f"{label}: {text}" + (f", objective {m['objective']:.6g}, "
                                                     f"{answer['wall_s']:.1f} s" if m else ""),
                               done=status == FINISHED, failed=status == FAILED, running=-1)
        progress.close()
    finally:
        ray.shutdown()
    outcome.wall_s = time.monotonic() - started
    return outcome


def _attempt_facts(path) -> dict:
    """pid and host of an attempt whose worker died, from the note it wrote before solving."""
    try:
        facts = json.loads(path.read_text(encoding="utf-8"))
        return {"pid": facts.get("pid"), "host": facts.get("host")}
    except (OSError, ValueError):
        return {}


def _json_safe(value):
    """Measures as JSON holds them (NaN as JSON's NaN, tuples as lists)."""
    return json.loads(json.dumps(value, default=str))
