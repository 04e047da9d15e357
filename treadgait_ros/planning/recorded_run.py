"""What a bag of a planner run holds, recomputed: every GaitSolution through the GaitService
(planning.gait_service.from_message), the treadmill commands (tied belts, each belt, grade)
and the played vertical GRFs over time, and whether each stage's gait came in time
(metrics.stage_timing); the played joint angles against what the planner said it played, for
the jumps at transitions (metrics.playback_jumps).

Topics are those of one suite's namespace: given, or the one namespace whose gait/solution the
bag holds. Times in s since the recording's first message, speeds m/s, GRFs in body weights.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from treadgait_ros.errors import InputError
from treadgait_ros.metrics.asymmetry import SIDE_MEASURES
from treadgait_ros.metrics.gait import GAIT_MEASURES
from treadgait_ros.metrics.playback_jumps import PlaybackJumps, playback_jumps
from treadgait_ros.metrics.stage_timing import StageTiming, stage_timing
from treadgait_ros.graph import (BELT_SPEED_TOPIC, DIAGNOSTICS_TOPIC, GRF_TOPICS, INCLINE_TOPIC, JOINT_STATES_TOPIC,
                                 SIDE_BELT_SPEED_TOPICS, SOLUTION_TOPIC, qualified)
from treadgait_ros.models.naming import coordinate_kinds
from treadgait_ros.planning.gait_service import FEET, GaitService, RecordedGait
from treadgait_ros.recording.reader import BagReader
from treadgait_ros.recording.typestore import bag_typestore


@dataclass(frozen=True)
class RecordedRun:
    """A recorded run: its namespace, each solution recomputed with its receive time [s], the
    commanded (left) belt speed and played vertical GRF per foot as [(t [s], value)], stage
    timing, and the bag's messages with the typestore that decodes them (read once, for the
    plots); the joint-angle jumps of the playback (None: no joint_states or no planner
    diagnostics saying what played)."""

    namespace: str
    gaits: list[tuple[float, RecordedGait]]
    commands: list[tuple[float, float]]
    vertical_grf_bw: dict[str, list[tuple[float, float]]]
    stages: list[StageTiming]
    messages: list
    store: object
    jumps: PlaybackJumps | None = None

    @property
    def topics(self) -> set[str]:
        """The names of every topic the bag holds messages of."""
        return {m.topic for m in self.messages}


def suite_namespace(topics, namespace: str | None, bag: Path) -> str:
    """The namespace whose solutions to read: `namespace` if given, else the only one with a
    gait/solution topic; InputError naming the candidates otherwise."""
    if namespace is not None:
        return "/" + namespace.strip("/")
    suffix = "/" + SOLUTION_TOPIC
    found = sorted(t[: -len(suffix)] or "/" for t in topics if t == suffix or t.endswith(suffix))
    if not found:
        raise InputError(f"bag '{bag}': no {SOLUTION_TOPIC} message")
    if len(found) > 1:
        raise InputError(f"bag '{bag}': solutions of several suites ({', '.join(found)}); name one with --namespace")
    return found[0]


def read_run(bag: Path, service: GaitService, namespace: str | None = None) -> RecordedRun:
    """Read the bag once and recompute its run (InputError: no such bag, no solution, another model)."""
    reader = BagReader(bag)
    messages = reader.read_all()
    store = bag_typestore(reader)
    ns = suite_namespace(reader.topics, namespace, bag)
    solution = qualified(SOLUTION_TOPIC, ns)
    # what each command topic sets of (left [m/s], right [m/s], grade [deg])
    sets = {qualified(BELT_SPEED_TOPIC, ns): (0, 1), qualified(SIDE_BELT_SPEED_TOPICS["l"], ns): (0,),
            qualified(SIDE_BELT_SPEED_TOPICS["r"], ns): (1,), qualified(INCLINE_TOPIC, ns): (2,)}
    grf = {qualified(topic, ns): foot for foot, topic in GRF_TOPICS.items()}
    joints_topic, diagnostics = qualified(JOINT_STATES_TOPIC, ns), qualified(DIAGNOSTICS_TOPIC, ns)
    kinds = coordinate_kinds(service.model)
    samples, reports = [], []
    if not any(m.topic == solution for m in messages):
        raise InputError(f"bag '{bag}': no {solution} message")
    t0 = min(m.log_time_ns for m in messages) * 1e-9
    weight = service.model.weight
    gaits, commands, triples, vertical = [], [], [], {foot: [] for foot in GRF_TOPICS}
    latest = [None, None, 0.0]
    for m in messages:
        t = m.log_time_ns * 1e-9 - t0
        if m.topic == solution:
            try:
                gaits.append((t, service.from_message(store.deserialize_cdr(m.data, m.type_name))))
            except InputError as err:
                raise InputError(f"bag '{bag}': {err}") from None
        elif m.topic in sets:
            value = float(store.deserialize_cdr(m.data, m.type_name).data)
            for i in sets[m.topic]:
                latest[i] = value
            if 0 in sets[m.topic]:
                commands.append((t, value))
            if latest[0] is not None and latest[1] is not None:
                triples.append((t, tuple(latest)))
        elif m.topic in grf:
            vertical[grf[m.topic]].append((t, store.deserialize_cdr(m.data, m.type_name).wrench.force.z / weight))
        elif m.topic == joints_topic:
            msg = store.deserialize_cdr(m.data, m.type_name)
            samples.append((_stamp(msg) - t0, {n: p for n, p in zip(msg.name, msg.position)
                                               if kinds.get(n) == "rotational"}))
        elif m.topic == diagnostics:
            msg = store.deserialize_cdr(m.data, m.type_name)
            for status in msg.status:
                playing = [v.value for v in status.values if v.key == "playing"]
                if playing:
                    reports.append((_stamp(msg) - t0, playing[0]))
    solved = [(t, (g.surface.speed, g.surface.side_speed("r"), g.surface.grade_deg)) for t, g in gaits]
    jumps = None
    if samples and reports:
        names = sorted(samples[0][1])
        jumps = playback_jumps([t for t, _ in samples], [[q.get(n, np.nan) for n in names] for _, q in samples],
                               sorted(reports))
    return RecordedRun(ns, gaits, commands, vertical, stage_timing(triples, solved),
                       messages, store, jumps)


def _stamp(msg) -> float:
    """A stamped message's header time [s]."""
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def compare(gait: RecordedGait, rtol: float, atol: float) -> list[tuple[str, float, float | None, bool]]:
    """(name, recomputed, published or None, agrees) for every gait measure, the per-side ones
    and asymmetries (when published: bags from before them lack them), the GRFs and the
    strategy's fields; a value agrees when |recomputed - published| <= atol + rtol |published|."""
    rows = []
    names = GAIT_MEASURES + tuple(n for n in SIDE_MEASURES if n in gait.published)
    for name in names:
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
