"""Planner node: predicted gait for the commanded treadmill, published and played back in real time.

Subscribes to std_msgs/Float64 treadmill/belt_speed_cmd [m/s, + = belt moving posteriorly: both
belts], treadmill/left/belt_speed_cmd and treadmill/right/belt_speed_cmd [m/s: one belt each;
unequal belts are split belts, the full-stride problem] and treadmill/incline_cmd [deg, uphill
positive; 0 until commanded]; a NaN, negative or out-of-limit command is logged as an error and
ignored. On tied level belts it also reads treadmill/protocol_status: when a stage ramps from
the playing gait's speed to another, a cached transition between the two cached gaits
(problems/gait_transition) plays through the ramp, from the old gait's next stride start to the
new gait; without one the gaits swap as below once the ramp's commands settle, the log says
so, and the transition is solved (in the worker, when idle) for the next time. The commanded
surface is the belts' speeds and the grade; a new one is served
from the disk cache at once, else solved in the worker thread (planning.worker: the latest command
only, once it has held `settle_time` s and been seen again, warm-started from the nearest
cached gait). Serves
treadgait_msgs/SolveGait gait/solve. A new gait (served or solved) is played and published unless
the commanded speed's gait already plays (a late solve of an older command is only cached). Names
are relative to the node's namespace (nodes/__init__). Publishes:
  gait/solution       treadgait_msgs/GaitSolution (latched)
  gait/trajectory     trajectory_msgs/JointTrajectory, the stride (latched)
and at `playback_rate` the gait playing (the last good one while a solve runs; planning.playback):
  joint_states        sensor_msgs/JointState (coordinates, then the two belt joints)
  tf                  tf2_msgs/TFMessage, frames of the URDF (REP 103, root "treadmill": the
                      belt's frame) under "room" (level: the treadmill pitched by the grade)
  grf/left, grf/right geometry_msgs/WrenchStamped on each foot, frame "treadmill" (ROS axes),
                      torque about the treadmill origin
  grf/left_bw, grf/right_bw  geometry_msgs/Vector3Stamped, that force in body weights
  grf/markers         visualization_msgs/MarkerArray, each foot's GRF as an arrow from its centre
                      of pressure (0.5 m a body weight; deleted in swing)
once: tf_static (fixed joints) and robot_description (URDF of the model), both latched;
at `status_rate`: diagnostics diagnostic_msgs/DiagnosticArray with the solver's progress and
what plays (key `playing`: GaitPlayback.playing; bag-validate finds the transitions by it).

Parameters `intervals`, `tolerance` and `speed_limits` (defaults: the gait settings') change at
run time: a change is checked like the settings file and applied from the next solve, or refused
with the reason. The others are read at startup (read-only).
"""
from __future__ import annotations

import math
import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np
import rclpy
from builtin_interfaces.msg import Duration
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, TransformStamped, Vector3, Vector3Stamped, WrenchStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA, Float64, String
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray
from treadgait_msgs.msg import GaitSolution, ProtocolStatus
from treadgait_msgs.srv import SolveGait

from treadgait_ros.collocation.transcription import max_intervals
from treadgait_ros.errors import InputError, TreadgaitError
from treadgait_ros.models.naming import speed_path, value_path
from treadgait_ros.graph import (BELT_SPEED_TOPIC, DESCRIPTION_TOPIC, DIAGNOSTICS_TOPIC, GRF_BW_TOPICS,
                                 GRF_MARKERS_TOPIC, GRF_TOPICS, INCLINE_TOPIC, JOINT_STATES_TOPIC, PROTOCOL_STATUS_TOPIC,
                                 SIDE_BELT_SPEED_TOPICS, SOLUTION_TOPIC, SOLVE_SERVICE, TF_STATIC_TOPIC, TF_TOPIC,
                                 TRAJECTORY_TOPIC)
from treadgait_ros.nodes import declare, declare_gait_settings, speed_limits_value
from treadgait_ros.nodes.lifecycle import close, create, quiet_shutdown
from treadgait_ros.nodes.live import declare_live_view
from treadgait_ros.nodes.qos import LATCHED, STREAM
from treadgait_ros.planning import GaitPlayback, GaitService, SolveWorker, surface_key
from treadgait_ros.planning.stage_ramp import stage_ramp
from treadgait_ros.problems.gait_transition import SpeedRamp
from treadgait_ros.problems.surface import Surface, SurfaceKind
from treadgait_ros.settings import DATA_DIR
from treadgait_ros.visualization import belt_transform, body_transforms, model_to_urdf, room_transform, tree_transforms
from treadgait_ros.visualization.grf_arrows import COLORS, grf_arrow
from treadgait_ros.visualization.urdf import BELT_JOINTS, ROOT

LOG_EVERY = 25   # solver iterations between progress log lines
RUNTIME = ("intervals", "tolerance", "speed_limits")   # parameters a running planner applies
POLL_S = 0.05   # s between checks of a SolveGait call's wait for its solve


def _seconds(value: float) -> Duration:
    """builtin_interfaces/Duration of value [s] >= 0."""
    sec = int(math.floor(value))
    return Duration(sec=sec, nanosec=min(int(round((value - sec) * 1e9)), 999_999_999))


def _model_file(value: str) -> Path:
    """A model path parameter: as given, else under treadgait_ros/data."""
    path = Path(value).expanduser()
    return path if path.is_file() else DATA_DIR / value


def _edits_files(value) -> tuple[str, ...]:
    """The model_edits parameter as files: one file, a list of them, or empty ("": none)."""
    files = [value] if isinstance(value, str) else value
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        raise InputError(f"parameter 'model_edits' must be a file or a list of files, got {value!r}")
    return tuple(f for f in files if f)


class PlannerNode(Node):
    """Raises TreadgaitError at construction for a bad parameter, settings file or model."""

    def __init__(self):
        super().__init__("planner")
        model_file = declare(self, "model_file", "", ".osim model (path or under treadgait_ros/data); empty: gait.yaml's")
        gait = declare_gait_settings(self, "[lower, upper] m/s of admissible commands (run time: at once)",
                                     dynamic=True)
        edits_files = declare(self, "model_edits", [str(f) for f in gait.model_edits] or "",
                              "model edits YAMLs (models.ModelEdits; path or under config/) applied in order, or one; "
                              "default: gait.yaml's model_edits; \"\": the model file unedited", any_type=True)
        intervals = declare(self, "intervals", gait.intervals, "mesh intervals of a half cycle (run time: next solve)",
                            low=1, high=max_intervals(), dynamic=True)
        tolerance = declare(self, "tolerance", gait.tolerance, "IPOPT tolerance (run time: next solve)",
                            low=1e-12, high=1.0, dynamic=True)
        cache_folder = declare(self, "cache_folder", "~/.cache/treadgait_ros/planner", "folder of cached solutions")
        self.settle = declare(self, "settle_time", 0.5, "s a new uncached command must hold (and be seen again) before its solve",
                              low=0.0, high=3600.0, dynamic=True)
        playback_rate = declare(self, "playback_rate", 50.0, "Hz of joint_states, tf and grf/* playback",
                                low=0.1, high=1000.0)
        status_rate = declare(self, "status_rate", 2.0, "Hz of diagnostics", low=0.1, high=100.0)
        self.service_timeout = declare(self, "service_timeout", 600.0, "s a gait/solve call waits for its solve",
                                       low=1.0, high=86400.0, dynamic=True)
        warmup = declare(self, "warmup_speed", 0.0, "m/s solved (or read from the cache) and played at startup; 0: none")
        settings = gait.with_overrides(intervals=intervals, tolerance=tolerance,
                                       model_file=_model_file(model_file) if model_file else None,
                                       model_edits=_edits_files(edits_files))
        self.service = GaitService(settings, cache_folder=cache_folder)
        warmup = self.service.surface(warmup, what="parameter 'warmup_speed'") if warmup else None
        self.model = self.service.model

        self.playback = GaitPlayback(self.model)
        self.belts = {"l": None, "r": None}      # commanded speed [m/s] of each belt (None: not yet)
        self.grade = 0.0                         # commanded grade [deg]
        self.target = None                       # the commanded Surface, once both belts have a speed
        self.rejected: str | None = None         # the last rejected command, logged once
        self.last_error = ""
        self.solved = 0
        self._waiters: dict[int, list] = {}      # speed key -> [[threading.Event, plan or message]]
        self._lock = threading.Lock()
        self.stage = None                        # (stage, repeat) of the last protocol status
        self._wanted: list[SpeedRamp] = []       # ramps met before their end gait was cached
        self.worker = SolveWorker(self.service, self._on_plan, self._on_failure, self._on_progress,
                                  self._on_transition)
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.solution_pub = self.create_publisher(GaitSolution, SOLUTION_TOPIC, LATCHED)
        self.trajectory_pub = self.create_publisher(JointTrajectory, TRAJECTORY_TOPIC, LATCHED)
        self.joint_pub = self.create_publisher(JointState, JOINT_STATES_TOPIC, STREAM)
        self.tf_pub = self.create_publisher(TFMessage, TF_TOPIC, STREAM)
        self.grf_pubs = {foot: self.create_publisher(WrenchStamped, topic, STREAM) for foot, topic in GRF_TOPICS.items()}
        self.grf_bw_pubs = {foot: self.create_publisher(Vector3Stamped, topic, STREAM)
                            for foot, topic in GRF_BW_TOPICS.items()}
        self.markers_pub = self.create_publisher(MarkerArray, GRF_MARKERS_TOPIC, STREAM)
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, STREAM)
        self.create_publisher(String, DESCRIPTION_TOPIC, LATCHED).publish(String(data=model_to_urdf(self.model)))
        self._publish_static(self.create_publisher(TFMessage, TF_STATIC_TOPIC, LATCHED))
        self.create_subscription(Float64, BELT_SPEED_TOPIC, lambda msg: self._command(msg, ("l", "r")), STREAM)
        for side, topic in SIDE_BELT_SPEED_TOPICS.items():
            self.create_subscription(Float64, topic, lambda msg, side=side: self._command(msg, (side,)), STREAM)
        self.create_subscription(Float64, INCLINE_TOPIC, self._incline, STREAM)
        self.create_subscription(ProtocolStatus, PROTOCOL_STATUS_TOPIC, self._protocol_status, STREAM)
        self.create_service(SolveGait, SOLVE_SERVICE, self._solve)
        self.live = declare_live_view(self, False)   # serves what this node publishes (and the protocol's)
        self.create_timer(1.0 / playback_rate, self._play)
        self.create_timer(1.0 / status_rate, self._status)
        self.worker.start()
        self.get_logger().info(f"planner for {self.service.model_id}: {self._describe(self.service)}, cache "
                               f"{self.service.cache.folder} ({len(self.service.cache.speeds())} entries)")
        if warmup is not None:   # once the executor spins, like any command
            self._warmup_timer = self.create_timer(0.0, lambda: self._warm_up(warmup))

    @staticmethod
    def _describe(service: GaitService) -> str:
        s = service.settings
        lo, hi = s.speed_limits
        return f"{s.intervals} intervals, tolerance {s.tolerance:g}, speeds [{lo:g}, {hi:g}] m/s"

    def _on_set_parameters(self, parameters) -> SetParametersResult:
        """Apply a run-time change of intervals, tolerance or speed_limits (checked as settings:
        a refusal names the value), settle_time and service_timeout; read-only ones never get here."""
        changes = {p.name: p.value for p in parameters if p.name in RUNTIME}
        try:
            overrides = {k: v for k, v in changes.items() if k != "speed_limits"}
            if "speed_limits" in changes:
                overrides["speed_limits"] = speed_limits_value(changes["speed_limits"])
            service = self.service.with_settings(**overrides) if overrides else self.service
        except TreadgaitError as err:
            return SetParametersResult(successful=False, reason=str(err))
        for p in parameters:
            if p.name == "settle_time":
                self.settle = p.value
            elif p.name == "service_timeout":
                self.service_timeout = p.value
        if service is not self.service:
            self.service = service
            self.worker.use(service)
            self.get_logger().info(f"parameters changed: {self._describe(service)} from the next solve")
        return SetParametersResult(successful=True)

    # commands and service -------------------------------------------------------------------
    def _command(self, msg: Float64, sides: tuple[str, ...]) -> None:
        """A belt-speed command for the belts `sides` ('l', 'r'): checked, then the surface retargeted."""
        topic = BELT_SPEED_TOPIC if len(sides) == 2 else SIDE_BELT_SPEED_TOPICS[sides[0]]
        try:
            speed = self.service.settings.check_speed(msg.data)
        except InputError as err:
            self._reject(topic, msg.data, err)
            return
        self.rejected = None
        self.belts.update({side: speed for side in sides})
        self._retarget()

    def _incline(self, msg: Float64) -> None:
        """A grade command [deg]: checked, then the surface retargeted."""
        try:
            self.grade = self.service.settings.check_grade(msg.data)
        except InputError as err:
            self._reject(INCLINE_TOPIC, msg.data, err)
            return
        self.rejected = None
        self._retarget()

    def _protocol_status(self, msg: ProtocolStatus) -> None:
        """A new stage that ramps the tied level belts away from the playing gait's speed
        (planning.stage_ramp): play the cached transition, else say that the gaits swap and
        queue it for the next time."""
        stage = (msg.stage_index, msg.repeat_index)
        if stage == self.stage:
            return
        first, self.stage = self.stage is None, stage
        ramp = stage_ramp(msg, msg.state == ProtocolStatus.STATE_RUNNING, first, self.playback.surface,
                          self.playback.in_transition, self.service.settings.check_speed)
        if ramp is None:
            return
        label = ramp.label
        end = self.service.cached(Surface(SurfaceKind.TREADMILL, ramp.end))
        transition = self.service.cached_transition(ramp) if end is not None else None
        if transition is None:
            queued = end is not None
            if queued:
                self.worker.request_transition(ramp)
            else:
                with self._lock:
                    self._wanted += [] if ramp in self._wanted else [ramp]
            self.get_logger().info(f"transition {label} not ready: the gaits swap once the ramp's commands settle"
                                   + ("; solving it for the next time" if queued else
                                      f" (the {ramp.end:.3f} m/s gait is not cached yet: solving the transition "
                                      "once it is)"))
            return
        now = time.monotonic()
        begins = self.playback.transition(transition, end, now)
        self.solution_pub.publish(self._solution_msg(end))
        self.trajectory_pub.publish(self._trajectory_msg(end))
        self.get_logger().info(f"playing the transition {label} from the next stride start (in {begins - now:.2f} s), "
                               f"then {end.surface.belts_label}")

    def _on_transition(self, ramp: SpeedRamp, measures: dict) -> None:
        self.get_logger().info(f"solved the transition {ramp.label}: "
                               f"{measures['status']}, {measures['iterations']} iterations, "
                               f"{measures['solve_time_s']:.1f} s; cached")

    def _reject(self, topic: str, value, err) -> None:
        """Log a rejected command once (until another value comes)."""
        if repr(value) != self.rejected:
            self.rejected = repr(value)
            self.get_logger().error(f"rejected command on {self.resolve_topic_name(topic)}: {err}; "
                                    "keeping the current gait")

    def _retarget(self) -> None:
        """The commanded surface (both belts known): served from the cache, else queued for the worker."""
        left, right = self.belts["l"], self.belts["r"]
        if left is None or right is None:
            return   # a split-belt treadmill waits for its other belt
        surface = self.service.surface(left, right_speed=None if right == left else right, grade=self.grade)
        if self.target is not None and surface_key(surface) == surface_key(self.target):
            self.worker.confirm(surface)   # the pending command holds
            return
        self.target = surface
        playing = self.playback.surface
        if playing is not None and surface_key(playing) == surface_key(surface):
            self.worker.cancel_command()
            return   # already playing (e.g. the warm-up gait)
        if self.playback.in_transition:
            return   # a transition plays through the ramp's commands to its end gait
        plan = self.service.cached(surface)
        if plan is not None:
            self.worker.cancel_command()
            self._adopt(plan)
        else:
            self.get_logger().debug(f"command {surface.belts_label}: not cached, solving once it holds "
                                    f"{self.settle:g} s")
            self.worker.request(surface, settle=self.settle)

    def _warm_up(self, surface) -> None:
        """Play the gait of a surface before any command: from the cache, else solved first."""
        self._warmup_timer.cancel()
        plan = self.service.cached(surface)
        if plan is not None:
            self._adopt(plan)
        else:
            self.get_logger().info(f"warming up: solving {surface.belts_label} before any command")
            self.worker.request(surface, keep=True)

    async def _solve(self, request, response):
        """SolveGait: the cached gait (use_cache), else a solve of its own, awaited (the executor
        plays and takes commands meanwhile: its one thread is never blocked)."""
        try:
            surface = self.service.surface(request.belt_speed)
        except InputError as err:
            response.success, response.message = False, str(err)
            return response
        speed = surface.speed
        outcome = self.service.cached(surface) if request.use_cache else None
        if outcome is None:
            waiter = [threading.Event(), None]
            with self._lock:
                self._waiters.setdefault(surface_key(surface), []).append(waiter)
            self.worker.request(surface, keep=True)
            if not await self._set_within(waiter[0], self.service_timeout):
                response.success, response.message = False, f"no solution within {self.service_timeout:g} s"
                return response
            outcome = waiter[1]
        if isinstance(outcome, str):
            response.success, response.message = False, outcome
        else:
            response.success = outcome.converged
            response.message = f"{speed:.3f} m/s: " + ("from the cache" if outcome.from_cache else "solved")
            response.solution = self._solution_msg(outcome)
        return response

    def _set_within(self, event: threading.Event, timeout: float) -> Future:
        """A future done with True once `event` is set, with False after `timeout` s; checked by
        a timer of this node's executor every POLL_S s."""
        done, deadline = Future(), time.monotonic() + timeout

        def check():
            if event.is_set() or time.monotonic() >= deadline:
                timer.cancel()
                self.destroy_timer(timer)
                done.set_result(event.is_set())

        timer = self.create_timer(POLL_S, check)
        return done

    # worker callbacks (solver thread) --------------------------------------------------------
    def _resolve(self, surface, outcome) -> None:
        """Answer the service calls waiting for a surface with a plan or a failure message."""
        with self._lock:
            waiters = self._waiters.pop(surface_key(surface), [])
        for waiter in waiters:
            waiter[1] = outcome
            waiter[0].set()

    def _on_plan(self, plan) -> None:
        self.solved += 1
        m = plan.measures
        self.get_logger().info(f"solved {plan.surface.belts_label}: {m['status']}, {m['iterations']} iterations, "
                               f"{m['solve_time_s']:.1f} s, {m['evaluation']}; cached")
        playing, target = self.playback.surface, self.target
        if self.playback.in_transition:
            self.get_logger().info(f"not playing {plan.surface.belts_label}: a transition plays")
        elif playing is not None and target is not None and \
                surface_key(playing) == surface_key(target) != surface_key(plan.surface):
            self.get_logger().info(f"not playing {plan.surface.belts_label}: the commanded "
                                   f"{target.belts_label} plays")
        else:
            self._adopt(plan)   # the commanded gait, or at least more recent than the one playing
        self._resolve(plan.surface, plan)
        self._request_wanted()

    def _request_wanted(self) -> None:
        """Queue the transitions met before their end gait was cached, once both gaits are."""
        cache = self.service.cache   # membership only: the entries are read when the transition is solved
        with self._lock:
            ready = [r for r in self._wanted if cache is not None and all(
                Surface(SurfaceKind.TREADMILL, v) in cache for v in (r.start, r.end))]
            self._wanted = [r for r in self._wanted if r not in ready]
        for ramp in ready:
            self.get_logger().info(f"both gaits of the transition {ramp.label} are cached: solving it for the next time")
            self.worker.request_transition(ramp)

    def _on_failure(self, surface, message: str) -> None:
        what = surface.belts_label if isinstance(surface, Surface) else surface.label
        self.last_error = f"{what}: {message}"
        self.get_logger().error(f"solve at {self.last_error}; keeping the current gait")
        if isinstance(surface, Surface):
            self._resolve(surface, message)

    def _on_progress(self, progress) -> None:
        if progress.state == "solving" and progress.iteration % LOG_EVERY == 0:
            self.get_logger().info(f"solving {progress.surface.belts_label}: {progress.stage} iteration {progress.iteration}, "
                                   f"infeasibility {progress.infeasibility:.2e}, {progress.elapsed_s:.1f} s")

    # publishing --------------------------------------------------------------------------------
    def _adopt(self, plan) -> None:
        """Play `plan` and publish it (solution and trajectory)."""
        self.playback.swap(plan, time.monotonic())
        self.solution_pub.publish(self._solution_msg(plan))
        self.trajectory_pub.publish(self._trajectory_msg(plan))
        self.get_logger().info(f"playing {plan.surface.belts_label}" + (" (from the cache)" if plan.from_cache else ""))

    def _solution_msg(self, plan) -> GaitSolution:
        """GaitSolution of a plan (GaitService.message_fields), stamped now in the treadmill frame."""
        fields = self.service.message_fields(plan)
        for foot in ("grf_left", "grf_right"):
            fields[foot] = [Vector3(x=x, y=y, z=z) for x, y, z in fields[foot].tolist()]
        msg = GaitSolution(**fields)
        msg.header.stamp, msg.header.frame_id = self.get_clock().now().to_msg(), ROOT
        return msg

    def _trajectory_msg(self, plan) -> JointTrajectory:
        """The stride as a JointTrajectory (OpenSim coordinate values and speeds)."""
        stride = plan.stride
        names = list(self.model.coordinate_names)
        q = np.column_stack([stride[value_path(self.model, c)] for c in names])
        qd = np.column_stack([stride[speed_path(self.model, c)] for c in names])
        msg = JointTrajectory(joint_names=names)
        msg.header.stamp, msg.header.frame_id = self.get_clock().now().to_msg(), ROOT
        msg.points = [JointTrajectoryPoint(positions=p.tolist(), velocities=v.tolist(), time_from_start=_seconds(t))
                      for p, v, t in zip(q, qd, stride.time - stride.time[0])]
        return msg

    def _publish_static(self, publisher) -> None:
        stamp = self.get_clock().now().to_msg()
        publisher.publish(TFMessage(transforms=[self._transform(t, stamp) for t in tree_transforms(self.model).fixed()]))

    @staticmethod
    def _transform(transform, stamp) -> TransformStamped:
        out = TransformStamped()
        out.header.stamp, out.header.frame_id, out.child_frame_id = stamp, transform.parent, transform.child
        (out.transform.translation.x, out.transform.translation.y, out.transform.translation.z) = map(
            float, transform.translation)
        (out.transform.rotation.x, out.transform.rotation.y, out.transform.rotation.z,
         out.transform.rotation.w) = map(float, transform.quaternion)
        return out

    def _play(self) -> None:
        """Publish the playback's current instant: joint states, transforms, foot wrenches."""
        sample = self.playback.sample(time.monotonic())
        stamp = self.get_clock().now().to_msg()
        belts = {side: belt_transform(x, side) for side, x in sample.belt_x.items()}
        joints = JointState(name=list(self.model.coordinate_names) + [BELT_JOINTS[s] for s in belts],
                            position=sample.q.tolist() + [float(b.translation[0]) for b in belts.values()],
                            velocity=sample.qd.tolist() + [-sample.belt_speed(s) for s in belts])
        joints.header.stamp = stamp
        self.joint_pub.publish(joints)
        grade = 0.0 if sample.surface is None else sample.surface.grade_deg
        transforms = body_transforms(self.model, sample.q, fixed=False) + list(belts.values()) + [room_transform(grade)]
        self.tf_pub.publish(TFMessage(transforms=[self._transform(t, stamp) for t in transforms]))
        for foot, (force, torque) in sample.wrench.items():
            msg = WrenchStamped()
            msg.header.stamp, msg.header.frame_id = stamp, ROOT
            msg.wrench.force = Vector3(x=float(force[0]), y=float(force[1]), z=float(force[2]))
            msg.wrench.torque = Vector3(x=float(torque[0]), y=float(torque[1]), z=float(torque[2]))
            self.grf_pubs[foot].publish(msg)
            in_bw = Vector3Stamped(vector=Vector3(x=float(force[0]) / self.model.weight,
                                                  y=float(force[1]) / self.model.weight,
                                                  z=float(force[2]) / self.model.weight))
            in_bw.header.stamp, in_bw.header.frame_id = stamp, ROOT
            self.grf_bw_pubs[foot].publish(in_bw)
        self.markers_pub.publish(self._markers(sample, stamp))

    def _markers(self, sample, stamp) -> MarkerArray:
        """Each foot's GRF as an arrow from its centre of pressure (deleted while in swing)."""
        markers = []
        for i, (foot, (force, _)) in enumerate(sample.wrench.items()):
            marker = Marker(ns="grf", id=i, type=Marker.ARROW)
            marker.header.stamp, marker.header.frame_id = stamp, ROOT
            arrow = grf_arrow(force, sample.cop[foot], self.model.weight, self.service.settings.grf_threshold)
            if arrow is None:
                marker.action = Marker.DELETE
            else:
                marker.action = Marker.ADD
                marker.points = [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in arrow]
                marker.scale = Vector3(x=0.02, y=0.04, z=0.06)   # shaft and head diameters, head length [m]
                marker.color = ColorRGBA(r=COLORS[foot][0], g=COLORS[foot][1], b=COLORS[foot][2], a=COLORS[foot][3])
                marker.pose.orientation.w = 1.0
            markers.append(marker)
        return MarkerArray(markers=markers)

    def _status(self) -> None:
        """DiagnosticArray: OK idle, WARN solving or waiting, ERROR after a failed solve."""
        playing = self.playback.speed   # read first: the worker is idle before a new gait plays,
        p = self.worker.progress        # so "solving" is never paired with the gait it produced
        if p.state == "solving":
            text = f"solving {p.surface.belts_label}: {p.stage} iteration {p.iteration}, {p.elapsed_s:.1f} s"
        elif p.state == "waiting":
            text = f"waiting for command {p.surface.belts_label} to settle"
        else:
            text = "idle" + (f", playing {playing:.3f} m/s" if playing is not None else ", no gait yet")
        level = DiagnosticStatus.WARN if p.state != "idle" else (
            DiagnosticStatus.ERROR if self.last_error else DiagnosticStatus.OK)
        values = {"state": p.state, "target_speed_mps": None if self.target is None else self.target.speed,
                  "target_right_belt_speed_mps": None if self.target is None else self.target.side_speed("r"),
                  "target_grade_deg": self.grade, "playing_speed_mps": playing, "playing": self.playback.playing,
                  "solving_speed_mps": p.speed, "stage": p.stage, "iteration": p.iteration,
                  "objective": p.objective, "infeasibility": p.infeasibility, "elapsed_s": p.elapsed_s,
                  "guess_speed_mps": p.guess_speed, "solved": self.solved,
                  "cached_speeds": len(self.service.cache.speeds()), "last_error": self.last_error}
        status = DiagnosticStatus(level=level, name="treadgait planner", message=text, hardware_id=self.service.model_id,
                                  values=[KeyValue(key=k, value="" if v is None else str(v)) for k, v in values.items()])
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_pub.publish(array)


def main(args=None) -> int:
    """Console script `planner`: exit 0 on SIGINT / SIGTERM, 2 for bad parameters or model."""
    node = create("planner", PlannerNode, args)
    if node is None:
        return 2
    # one thread: rclpy's MultiThreadedExecutor spent half its time in its own bookkeeping while a
    # protocol streamed commands, and playback fell to 7-16 Hz (2026-12-21); nothing here blocks
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        with quiet_shutdown():
            executor.spin()
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)   # a second interrupt must not cut the cleanup short
        stopped = node.worker.stop()
        if node.live is not None:
            node.live.close()
        executor.shutdown()
        close(node)
    rclpy.logging.get_logger("planner").info("stopped" if stopped else "stopped; the solver thread did not end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
