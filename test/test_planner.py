"""The planner node in its own process: cached and uncached speeds, playback, service, bad input,
and protocol -> planner -> recorder end to end (checked with bag-validate)."""
from __future__ import annotations

import json
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from rosbags.rosbag2 import Reader as RosbagsReader

from conftest import UNEDITED_CONFIG
from ros_env import REPO, TOPIC_TYPES, node, probe, requires_msgs, wait_until  # noqa: F401 (probe: fixture)
from treadgait_ros.recording.typestore import bag_typestore
from treadgait_ros.visualization.foxglove_layout import layout_topics
from treadgait_ros.cli.main import main as treadgait
from treadgait_ros.planning import SolutionCache
from treadgait_ros.plotting.bag_frames import bag_frames_figure, bag_link_positions
from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.surface import Surface
from treadgait_ros.recording.reader import BagReader

pytestmark = [pytest.mark.ros, requires_msgs]

INTERVALS = 8
CACHED = (1.0, 1.3)      # m/s, solved once for the module (1.3 warm-started from 1.0)
UNCACHED = 1.6          # m/s, warm-started from 1.3 in the test
LATCHED_DEPTH = 1


@pytest.fixture(scope="module")
def seeded(tmp_path_factory, coarse_gait):
    """A cache folder holding CACHED speeds at INTERVALS mesh intervals (solved with the library:
    the first is conftest's coarse gait, the second warm-started from it)."""
    folder = tmp_path_factory.mktemp("cache")
    settings, model, first = coarse_gait
    assert first.surface.speed == CACHED[0] and settings.intervals == INTERVALS
    cache = SolutionCache(folder, settings)
    cache.put(CACHED[0], first.half, first.measures)
    second = GaitPredictor(model, settings).predict(Surface("treadmill", CACHED[1]), first.half)
    assert second.measures["converged"]
    cache.put(CACHED[1], second.half, second.measures)
    return folder, model


def params_file(tmp_path, cache_folder, **extra):
    """A planner params file in tmp_path: the test mesh, the given cache."""
    path = tmp_path / "planner.yaml"
    values = {"intervals": INTERVALS, "cache_folder": str(cache_folder), "gait_config": str(UNEDITED_CONFIG), **extra}
    path.write_text(yaml.safe_dump({"planner": {"ros__parameters": values}}))
    return path


def latched():
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=LATCHED_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def start_planner(tmp_path, cache_folder, name="planner", **extra):
    planner = node("planner", tmp_path, "--params-file", str(params_file(tmp_path, cache_folder, **extra)), name=name)
    planner.wait_for_output("[planner]: planner for 2D_gait@", timeout=30.0)
    return planner


def command(probe, speed: float):
    """Publish one belt-speed command from the probe (publisher made once per probe)."""
    from std_msgs.msg import Float64

    if not hasattr(probe, "speed_pub"):
        probe.speed_pub = probe.node.create_publisher(Float64, "/treadmill/belt_speed_cmd", 10)
        assert probe.spin_until(lambda: probe.speed_pub.get_subscription_count() > 0)
    probe.speed_pub.publish(Float64(data=speed))


def diagnostics_values(array) -> dict:
    return {kv.key: kv.value for kv in array.status[0].values}


def test_cached_speed_is_served_at_once_and_bad_commands_are_survived(tmp_path, seeded, probe):
    from sensor_msgs.msg import JointState
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import String
    from trajectory_msgs.msg import JointTrajectory

    folder, model = seeded
    planner = start_planner(tmp_path, folder)
    try:
        joints = probe.subscribe(JointState, "/joint_states")
        trajectories = probe.subscribe(JointTrajectory, "/gait/trajectory", latched())
        urdf = probe.subscribe(String, "/robot_description", latched())
        grf = probe.subscribe(WrenchStamped, "/grf/left")
        assert probe.spin_until(lambda: joints and urdf and grf)
        assert urdf[0].data.count("<link ") > len(model.body_names) and grf[0].header.frame_id == "treadmill"
        for bad, text in ((float("nan"), "belt speed nan m/s"), (-1.0, "belt speed -1.0 m/s"),
                          (100.0, "belt speed 100.0 m/s")):
            command(probe, bad)
            planner.wait_for_output(f"rejected command on /treadmill/belt_speed_cmd: {text} is outside the "
                                    f"admissible range [0.5, 2.0] m/s")
        seen = len(joints)
        probe.spin_for(0.5)
        assert planner.running() and len(joints) > seen + 10 and trajectories == []   # alive, still playing
        assert joints[-1].velocity[-1] == 0.0                                      # rest pose, belt still
        sent = time.monotonic()
        command(probe, CACHED[0])
        assert probe.spin_until(lambda: trajectories, timeout=5.0)
        latency = time.monotonic() - sent
        assert latency < 0.25, f"cached speed took {latency * 1e3:.0f} ms"
        trajectory = trajectories[0]
        assert list(trajectory.joint_names) == list(model.coordinate_names) and len(trajectory.points) > 2 * INTERVALS
        probe.spin_for(0.3)
        assert joints[-1].velocity[-1] == pytest.approx(-CACHED[0])                # the belt runs at the gait's speed
        planner.wait_for_output("playing 1.000 m/s (from the cache)")
    finally:
        assert planner.stop() == 0, planner.output()
    assert "Traceback" not in planner.output()


def test_uncached_speed_shows_progress_while_the_last_gait_plays(tmp_path, seeded, probe):
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory

    folder = tmp_path / "cache"
    shutil.copytree(seeded[0], folder)
    planner = start_planner(tmp_path, folder)
    try:
        joints = probe.subscribe(JointState, "/joint_states")
        trajectories = probe.subscribe(JointTrajectory, "/gait/trajectory", latched())
        diagnostics = probe.subscribe(DiagnosticArray, "/diagnostics")
        command(probe, CACHED[0])
        assert probe.spin_until(lambda: trajectories)
        command(probe, UNCACHED)
        assert probe.spin_until(lambda: diagnostics and diagnostics_values(diagnostics[-1])["state"] == "solving",
                                timeout=10.0)
        first = len(joints)
        started = time.monotonic()
        iterations = set()
        while len(trajectories) < 2 and time.monotonic() - started < 240:
            probe.spin_for(0.5)
            values = diagnostics_values(diagnostics[-1])
            if values["state"] == "solving":
                assert values["solving_speed_mps"] == str(UNCACHED) and values["playing_speed_mps"] == "1.0"
                assert diagnostics[-1].status[0].message.startswith(f"solving {UNCACHED:.3f} m/s: ")
                iterations.add(int(values["iteration"]))
        solving = joints[first:]
        assert len(trajectories) == 2, planner.output()
        elapsed = time.monotonic() - started
        assert len(iterations) >= 3                                   # progress visible, iteration by iteration
        assert len(solving) > 30 * elapsed * 0.8                      # playback went on at ~50 Hz (30 at least)
        before = [m for m in solving if m.velocity[-1] == pytest.approx(-CACHED[0])]
        assert len(before) > 0.5 * len(solving)                       # ... playing the last good gait (1.0 m/s)
        knee = [m.position[list(m.name).index("knee_angle_r")] for m in before]
        assert np.ptp(knee) > 0.3                                      # ... moving, not frozen
        probe.spin_for(0.3)
        assert joints[-1].velocity[-1] == pytest.approx(-UNCACHED)
        assert (folder.glob("*/speed_1600.json").__next__()).is_file()
        assert f"solved {UNCACHED:.3f} m/s: Solve_Succeeded" in planner.output()
    finally:
        assert planner.stop() == 0, planner.output()


def test_warmup_speed_plays_before_any_command_and_is_not_published_twice(tmp_path, seeded, probe):
    from trajectory_msgs.msg import JointTrajectory

    planner = start_planner(tmp_path, seeded[0], warmup_speed=CACHED[1])
    try:
        trajectories = probe.subscribe(JointTrajectory, "/gait/trajectory", latched())
        assert probe.spin_until(lambda: trajectories)                 # latched: published at startup
        planner.wait_for_output("playing 1.300 m/s (from the cache)")  # logged just after publishing
        command(probe, CACHED[1])
        probe.spin_for(1.0)
        assert len(trajectories) == 1                                 # the commanded gait already plays
    finally:
        assert planner.stop() == 0, planner.output()


SERVICE_CLIENT = """
import json, sys, rclpy
from treadgait_msgs.srv import SolveGait
rclpy.init()
node = rclpy.create_node("solve_client")
client = node.create_client(SolveGait, "/gait/solve")
assert client.wait_for_service(timeout_sec=15.0), "no /gait/solve"
out = []
for speed in json.loads(sys.argv[1]):
    future = client.call_async(SolveGait.Request(belt_speed=speed, use_cache=True))
    rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
    r = future.result()
    out.append({"success": r.success, "message": r.message, "speed": r.solution.belt_speed,
                "from_cache": r.solution.from_cache, "n": len(r.solution.time),
                "measures": dict(zip(r.solution.measure_names, r.solution.measure_values))})
print(json.dumps(out))
"""


def test_service_answers_from_the_cache_and_rejects_bad_speeds(tmp_path, seeded):
    planner = start_planner(tmp_path, seeded[0])
    try:
        done = subprocess.run([sys.executable, "-c", SERVICE_CLIENT, json.dumps([CACHED[1], float("nan"), 3.0])],
                              capture_output=True, text=True, timeout=60, cwd=REPO)
        assert done.returncode == 0, done.stderr
        cached, nan, fast = json.loads(done.stdout.strip().splitlines()[-1])
        assert cached["success"] and cached["from_cache"] and cached["speed"] == CACHED[1] and cached["n"] > 0
        assert cached["message"] == "1.300 m/s: from the cache" and 0.3 < cached["measures"]["step_length_m"] < 1.0
        assert not nan["success"] and "belt speed nan m/s is outside the admissible range" in nan["message"]
        assert not fast["success"] and "3.0 m/s is outside" in fast["message"]
        assert planner.running()
    finally:
        assert planner.stop() == 0, planner.output()


def test_sigint_during_a_solve_stops_promptly_without_a_cache_entry(tmp_path, probe):
    folder = tmp_path / "empty_cache"
    planner = start_planner(tmp_path, folder)
    command(probe, 1.1)
    planner.wait_for_output("solving 1.100 m/s: predictive reference_limited_memory: limited-memory iteration 25",
                           timeout=90.0)
    sent = time.monotonic()
    assert planner.stop(signal.SIGINT, timeout=30.0) == 0, planner.output()
    assert time.monotonic() - sent < 10.0 and "[planner]: stopped" in planner.output()
    assert not list(folder.glob("*/speed_*.json")) and not list(folder.glob("*/.tmp-*"))


def test_the_planner_runs_the_default_model_unless_told(tmp_path):
    """With neither gait_config nor model_edits the planner runs config/gait.yaml's model, the
    bundled model with its model_edits (the id names the edits, as `treadgait predict`'s);
    model_edits "" runs the model file unedited. Nothing is solved."""
    from treadgait_ros.planning import GaitService, model_id

    default = GaitService.from_files()
    assert "+edits@" in default.model_id
    unedited = model_id(default.settings.model_file, None, default.settings.conditional_switch_width)
    for args, expected in (((), default.model_id), (("-p", 'model_edits:=""'), unedited)):
        planner = node("planner", tmp_path, "-p", f"cache_folder:={tmp_path / 'cache'}", *args,
                       name=f"planner{len(args)}")
        try:
            planner.wait_for_output(f"[planner]: planner for {expected}: ", timeout=30.0)
        finally:
            assert planner.stop() == 0, planner.output()


@pytest.mark.parametrize(("args", "expected"), [
    (("-p", "playback_rate:=0.0"), "planner: error: parameter 'playback_rate' must lie in [0.1, 1000.0], got 0.0"),
    (("-p", "model_file:=no_such_model.osim"), "planner: error: "),
    (("-p", "intervals:=8.5"), "planner: error: parameter 'intervals':"),
    (("-p", "warmup_speed:=5.0"), "planner: error: parameter 'warmup_speed' 5.0 m/s is outside the admissible range"),
    # a list of edits files: the missing one named
    (("-p", f"model_edits:=[{REPO / 'config' / 'model_edits_heel_pads.yaml'}, no_such_edits.yaml]"),
     "planner: error: model_edits: no such model edits file(s): no_such_edits.yaml"),
    (("-p", "model_edits:=[1, 2]"), "planner: error: parameter 'model_edits' must be a file or a list of files, got [1, 2]"),
], ids=["rate", "model", "type", "warmup", "edits", "edits_type"])
def test_bad_parameters_exit_2(tmp_path, args, expected):
    planner = node("planner", tmp_path, *args)
    assert planner.wait(30.0) == 2
    assert expected in planner.output() and "Traceback" not in planner.output()




def test_protocol_planner_recorder_end_to_end_and_bag_validate_agrees(tmp_path, seeded, capsys):
    schedule = tmp_path / "schedule.yaml"
    schedule.write_text(yaml.safe_dump({"name": "two_speeds", "start_speed": CACHED[0], "stages": [
        {"speed": CACHED[0], "duration": 2.0}, {"speed": CACHED[1], "duration": 2.0, "ramp": 0.5}]}))
    bag = tmp_path / "bag"
    recorder = node("recorder", tmp_path, "--params-file", str(REPO / "config" / "recorder.yaml"),
                    "-p", f"output:={bag}", "-p", "flush_period:=0.2")
    planner = start_planner(tmp_path, seeded[0])
    protocol = node("protocol", tmp_path, "-p", f"schedule_file:={schedule}", "-p", "exit_on_finish:=true",
                    "-p", "start_delay:=3.0")
    try:
        assert protocol.wait(30.0) == 0, protocol.output()
        time.sleep(1.0)
    finally:
        assert planner.stop() == 0, planner.output()
        assert recorder.stop() == 0, recorder.output()
    with RosbagsReader(bag) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == TOPIC_TYPES
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts["/gait/solution"] == 2 and counts["/robot_description"] == 1 and counts["/tf_static"] == 1
    assert counts["/joint_states"] > 50 * 4 * 0.8 and counts["/tf"] == pytest.approx(counts["/joint_states"], abs=5)
    # Foxglove's 3D panel: every URDF link is placed by /tf or /tf_static (root: the treadmill frame)
    reader = BagReader(bag)
    messages = reader.read_all()
    store = bag_typestore(reader)
    decoded = [(m.topic, store.deserialize_cdr(m.data, m.type_name)) for m in messages
               if m.topic in ("/tf", "/tf_static", "/robot_description")]
    urdf = next(msg.data for topic, msg in decoded if topic == "/robot_description")
    placed = {t.child_frame_id for topic, msg in decoded if topic != "/robot_description" for t in msg.transforms}
    assert set(re.findall(r'<link name="([^"]+)"', urdf)) == placed | {"treadmill"}
    # the bundled Foxglove layout names only topics this bag holds, and its 3D view shows the model walking
    assert layout_topics((REPO / "config" / "foxglove" / "treadgait.json").read_text()) <= set(counts)
    start = min(m.log_time_ns for m in messages)
    playing = (min(m.log_time_ns for m in messages if m.topic == "/gait/solution") - start) * 1e-9
    instants = [playing + 0.3 + 0.2 * i for i in range(4)]                    # s into the recording
    links, arrows = bag_link_positions(bag, instants)
    pelvis = [p["pelvis"] for p in links]
    assert all(0.8 < p[2] < 1.1 for p in pelvis)                               # standing height, m
    feet = np.array([p["calcn_r"] - p["pelvis"] for p in links])
    assert np.ptp(feet[:, 0]) > 0.1                                            # the right foot swings
    assert any(arrows) and all(len(a) <= 2 for a in arrows)                    # GRF arrows, one a foot at most
    assert bag_frames_figure(bag, tmp_path / "frames.png", instants).stat().st_size > 10_000
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["agrees"] and [r["belt_speed_mps"] for r in report["results"]] == list(CACHED)
    assert all(r["from_cache"] for r in report["results"])
    rows = {row["name"]: row for row in report["results"][0]["rows"]}
    assert rows["step_length_m"]["published"] == pytest.approx(rows["step_length_m"]["recomputed"], abs=1e-6)


def test_recorder_killed_mid_run_is_repaired_and_its_bag_validates(tmp_path, seeded, capsys):
    """SIGKILL while the suite runs: bag-repair gives back every message the cut files hold, the
    mcap and rosbags readers open the bag by its index, and bag-validate agrees."""
    from mcap.reader import make_reader

    bag = tmp_path / "bag"
    recorder = node("recorder", tmp_path, "--params-file", str(REPO / "config" / "recorder.yaml"),
                    "-p", f"output:={bag}", "-p", "flush_period:=0.2")
    planner = start_planner(tmp_path, seeded[0], warmup_speed=CACHED[0])   # publishes its cached gait at once
    try:
        def recorded():
            return BagReader(bag).read_all() if list(bag.glob("*.mcap")) else []

        assert wait_until(lambda: sum(m.topic == "/gait/solution" for m in recorded()) == 1
                          and sum(m.topic == "/joint_states" for m in recorded()) > 50, 30.0), recorder.output()
        recorder.send(signal.SIGKILL)
        assert recorder.wait() == -signal.SIGKILL
    finally:
        assert planner.stop() == 0, planner.output()
    kept = recorded()
    assert not (bag / "metadata.yaml").exists()
    assert treadgait(["bag-repair", str(bag)]) == 0
    for path in bag.glob("*.mcap"):
        with path.open("rb") as stream:
            assert make_reader(stream).get_summary() is not None
    with RosbagsReader(bag) as reader:
        assert reader.message_count == len(kept)
    assert [(m.topic, m.log_time_ns) for m in BagReader(bag).read_all()] == [(m.topic, m.log_time_ns) for m in kept]
    capsys.readouterr()
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["agrees"]


def ramp_protocol(tmp_path, end: float, ramp: float, steady: float, after: float, delay: float):
    """The protocol node on a schedule from CACHED[0] m/s (for `steady` s) ramping to `end`
    m/s over `ramp` s (then `after` s), exiting when it is done, starting `delay` s after launch."""
    schedule = tmp_path / "schedule.yaml"
    schedule.write_text(yaml.safe_dump({"name": "ramp", "start_speed": CACHED[0], "stages": [
        {"speed": CACHED[0], "duration": steady}, {"speed": end, "duration": after, "ramp": ramp}]}))
    return node("protocol", tmp_path, "-p", f"schedule_file:={schedule}", "-p", "exit_on_finish:=true",
                "-p", f"start_delay:={delay}")


def test_a_ramp_to_an_uncached_gait_has_its_transition_solved_once_that_gait_is(tmp_path, seeded):
    """A stage that ramps 1.0 -> 1.15 m/s with only the 1.0 m/s gait cached: the gaits swap,
    the log says the transition waits for the 1.15 m/s gait; once that is solved, the planner
    solves the transition and caches it, for the next time."""
    folder, _ = seeded
    cache = tmp_path / "cache"
    shutil.copytree(folder, cache)
    planner = start_planner(tmp_path, cache, warmup_speed=CACHED[0])
    # a planner acts on a ramp only after it has seen the stage before it: 4 s of that stage
    # leave room for discovery on a loaded machine (2 s were not always enough)
    protocol = ramp_protocol(tmp_path, 1.15, 1.0, steady=4.0, after=4.0, delay=1.0)
    try:
        assert protocol.wait(40.0) == 0, protocol.output()
        planner.wait_for_output("transition 1.000 -> 1.150 m/s over 1 s not ready", timeout=5.0)
        planner.wait_for_output("(the 1.150 m/s gait is not cached yet: solving the transition once it is)",
                                timeout=5.0)
        planner.wait_for_output("[planner]: playing 1.150 m/s", timeout=120.0)
        planner.wait_for_output("both gaits of the transition 1.000 -> 1.150 m/s over 1 s are cached", timeout=5.0)
        planner.wait_for_output("[planner]: solved the transition 1.000 -> 1.150 m/s over 1 s: Solve_Succeeded",
                                timeout=300.0)
    finally:
        assert planner.stop() == 0, planner.output()
    from treadgait_ros.planning import GaitService
    from treadgait_ros.problems.gait_transition import SpeedRamp
    service = GaitService.from_files(UNEDITED_CONFIG, intervals=INTERVALS, cache_folder=cache)
    assert service.cached_transition(SpeedRamp(CACHED[0], 1.15, 1.0)) is not None


def test_ramp_plays_the_cached_transition_without_a_jump(tmp_path, seeded, capsys):
    """A stage that ramps 1.0 -> 1.3 m/s with the transition cached: the planner plays it from
    the next stride start to the 1.3 m/s gait, and the recorded /joint_states show no jump:
    between consecutive messages the joint angles move as their published speeds say (the
    step minus the mean speed times the time between the stamps), over the whole run no worse
    than in its steady walking before the ramp and at its end, twice for the sampling (a
    hand-over to the wrong phase leaves tenths of a radian); pairs whose stamps are not about a
    playback period apart are left out (a late timer tick). The raw step is not the measure
    here: on this mesh the transition's own joint speeds peak 10 % above steady walking's
    (8.5 against 7.7 rad/s)."""
    from treadgait_ros.models.naming import coordinate_kinds
    from treadgait_ros.planning import GaitService
    from treadgait_ros.problems.gait_transition import SpeedRamp, predict_transition

    folder, model = seeded
    cache = tmp_path / "cache"
    shutil.copytree(folder, cache)
    service = GaitService.from_files(UNEDITED_CONFIG, intervals=INTERVALS, cache_folder=cache)
    ramp = SpeedRamp(CACHED[0], CACHED[1], 1.0)
    plans = [service.cached(Surface("treadmill", v)) for v in CACHED]
    transition = predict_transition(service.predictor, ramp, plans[0], plans[1])
    assert transition.measures["converged"]
    service.cache.put_transition(ramp, transition.solution, transition.measures)
    bag = tmp_path / "bag"
    recorder = node("recorder", tmp_path, "--params-file", str(REPO / "config" / "recorder.yaml"),
                    "-p", f"output:={bag}", "-p", "flush_period:=0.2")
    planner = start_planner(tmp_path, cache, warmup_speed=CACHED[0])
    protocol = ramp_protocol(tmp_path, CACHED[1], ramp.ramp, steady=3.0, after=5.0, delay=2.0)
    try:
        assert protocol.wait(40.0) == 0, protocol.output()
        planner.wait_for_output("[planner]: playing the transition 1.000 -> 1.300 m/s over 1 s", timeout=5.0)
    finally:
        assert planner.stop() == 0, planner.output()
        assert recorder.stop() == 0, recorder.output()
    reader = BagReader(bag)
    messages = reader.read_all()
    store = bag_typestore(reader)
    joints, stages = [], []
    for m in messages:
        if m.topic == "/joint_states":
            msg = store.deserialize_cdr(m.data, m.type_name)
            joints.append((msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, np.array(msg.position),
                           np.array(msg.velocity)))
        elif m.topic == "/treadmill/protocol_status":
            msg = store.deserialize_cdr(m.data, m.type_name)
            stages.append((m.log_time_ns * 1e-9, msg.stage_index))
    kinds = coordinate_kinds(model)
    rotational = [i for i, c in enumerate(model.coordinate_names) if kinds[c] == "rotational"]
    t = np.array([s for s, _, _ in joints])
    q = np.array([p[rotational] for _, p, _ in joints])
    qd = np.array([v[rotational] for _, _, v in joints])
    # from the first played gait sample: before the warm-up gait is adopted the planner stands
    # at rest (zero speeds), and under a loaded suite a play tick can come first (CI, stop 34)
    played = int(np.argmax(np.any(qd != 0.0, axis=1)))
    t, q, qd = t[played:], q[played:], qd[played:]
    dt = np.diff(t)
    unexplained = np.max(np.abs(np.diff(q, axis=0) - 0.5 * (qd[1:] + qd[:-1]) * dt[:, None]), axis=1)
    on_time = np.abs(dt - np.median(dt)) < 0.5 * np.median(dt)   # a late tick's step is longer: not a jump
    ramp_start = next(log for log, stage in stages if stage == 1)   # stamps and log times: the system clock
    unexplained, t = unexplained[on_time], t[1:][on_time]
    before = unexplained[(t > t[0] + 0.5) & (t < ramp_start)]
    after = unexplained[t > t[-1] - 2.0]   # the end gait's steady walking (5 s of it); 2 s: under a loaded
                                             # suite a third of one second's ticks came late (34 on time)
    assert before.size > 40 and after.size > 40
    assert unexplained.max() <= 2.0 * max(before.max(), after.max())
    # bag-validate finds the transition by the planner's diagnostics: one window, from before
    # the ramp's stage began to after the ramp, with steady walking on both sides of it
    capsys.readouterr()
    treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--json"])
    jumps = json.loads(capsys.readouterr().out)["playback_jumps"]
    t0 = min(m.log_time_ns for m in messages) * 1e-9
    (x,) = jumps["transitions"]
    assert x["label"] == "1.000 -> 1.300 m/s" and x["jumps"] > 40 and x["steady_jumps"] > 80
    assert x["start_s"] < ramp_start - t0 + 1.2 and x["end_s"] > ramp_start - t0 + ramp.ramp
    # and no jump in it: measured 0.0455 rad against steady walking's 0.0496 (its joint speeds
    # peak 10 % above steady walking's, so its raw steps are larger; its jumps are not)
    assert 0 < jumps["steady_largest_jump_rad"] < 0.3 and x["smooth"]
