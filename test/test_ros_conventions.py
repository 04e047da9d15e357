"""ROS conventions of the node suite: relative names (two suites in two namespaces on one domain,
no crosstalk) and parameters changed at run time (applied, or refused with the reason)."""
from __future__ import annotations

import json
import time

import pytest
import yaml
from rosbags.rosbag2 import Reader as RosbagsReader

from conftest import COARSE_INTERVALS, COARSE_SPEED, UNEDITED_CONFIG
from ros_env import REPO, node, probe, requires_msgs  # noqa: F401 (probe: fixture)
from treadgait_ros.cli.main import main as treadgait
from treadgait_ros.planning import SolutionCache
from treadgait_ros.recording.reader import BagReader
from treadgait_ros.recording.typestore import bag_typestore

pytestmark = [pytest.mark.ros, requires_msgs]


@pytest.fixture(scope="module")
def cache_folder(tmp_path_factory, coarse_gait):
    """A planner cache holding conftest's coarse gait (COARSE_SPEED m/s, COARSE_INTERVALS intervals)."""
    folder = tmp_path_factory.mktemp("cache")
    settings, _, result = coarse_gait
    SolutionCache(folder, settings).put(COARSE_SPEED, result.half, result.measures)
    return folder


def planner_params(tmp_path, cache_folder, **extra):
    path = tmp_path / "planner.yaml"
    values = {"intervals": COARSE_INTERVALS, "cache_folder": str(cache_folder), "gait_config": str(UNEDITED_CONFIG), **extra}
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": values}}))
    return path


def suite(tmp_path, namespace: str, cache_folder, schedule_name: str):
    """Recorder, planner and protocol in one namespace; (processes, bag folder)."""
    folder = tmp_path / namespace.strip("/")
    folder.mkdir()
    schedule = folder / "schedule.yaml"
    schedule.write_text(yaml.safe_dump({"name": schedule_name, "start_speed": COARSE_SPEED,
                                        "stages": [{"speed": COARSE_SPEED, "duration": 3.0}]}))
    bag = folder / "bag"
    ns = ("-r", f"__ns:={namespace}")
    recorder = node("recorder", folder, *ns, "--params-file", str(REPO / "config" / "recorder.yaml"),
                    "-p", f"output:={bag}", "-p", "flush_period:=0.2")
    planner = node("planner", folder, *ns, "--params-file", str(planner_params(folder, cache_folder)))
    protocol = node("protocol", folder, *ns, "-p", f"schedule_file:={schedule}", "-p", "exit_on_finish:=true",
                    "-p", "start_delay:=4.0")
    return (recorder, planner, protocol), bag


def test_two_suites_in_two_namespaces_record_only_their_own_messages(tmp_path, cache_folder, capsys):
    suites = {ns: suite(tmp_path, ns, cache_folder, f"schedule of {ns}") for ns in ("/lab1", "/lab2")}
    try:
        for (_, _, protocol), _ in suites.values():
            assert protocol.wait(40.0) == 0, protocol.output()
        time.sleep(1.0)
    finally:
        for (recorder, planner, _), _ in suites.values():
            assert planner.stop() == 0, planner.output()
            assert recorder.stop() == 0, recorder.output()
    for ns, (_, bag) in suites.items():
        with RosbagsReader(bag) as reader:
            topics = {c.topic for c in reader.connections}
            counts = {c.topic: c.msgcount for c in reader.connections}
        assert all(t.startswith(ns + "/") for t in topics), topics
        assert {f"{ns}/gait/solution", f"{ns}/joint_states", f"{ns}/tf", f"{ns}/treadmill/belt_speed_cmd"} <= topics
        assert counts[f"{ns}/gait/solution"] == 1 and counts[f"{ns}/robot_description"] == 1
        reader = BagReader(bag)
        messages = reader.read_all()
        store = bag_typestore(reader)
        statuses = {store.deserialize_cdr(m.data, m.type_name).schedule_name for m in messages
                    if m.topic == f"{ns}/treadmill/protocol_status"}
        assert statuses == {f"schedule of {ns}"}        # the other suite's protocol never got in
        assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--json"]) == 0
        report = json.loads(capsys.readouterr().out)
        assert report["namespace"] == ns and report["agrees"] and report["solutions"] == 1


def set_parameters(probe, node_name: str, **values):
    """Set parameters of a node through its set_parameters service; {name: (successful, reason)}."""
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter

    client = probe.node.create_client(SetParameters, f"{node_name}/set_parameters")
    assert probe.spin_until(client.service_is_ready, 10.0)
    request = SetParameters.Request(parameters=[Parameter(k, value=v).to_parameter_msg() for k, v in values.items()])
    future = client.call_async(request)
    assert probe.spin_until(future.done, 10.0)
    return {k: (r.successful, r.reason) for k, r in zip(values, future.result().results)}


def test_parameters_change_at_run_time_or_are_refused_with_a_reason(tmp_path, cache_folder, probe):
    from std_msgs.msg import Float64
    from treadgait_msgs.msg import GaitSolution

    from treadgait_ros.nodes.qos import LATCHED

    planner = node("planner", tmp_path, "-r", "__ns:=/rt", "--params-file", str(planner_params(tmp_path, cache_folder)))
    solutions = probe.subscribe(GaitSolution, "/rt/gait/solution", LATCHED)
    command = probe.node.create_publisher(Float64, "/rt/treadmill/belt_speed_cmd", 10)
    try:
        planner.wait_for_output("planner for 2D_gait@", timeout=30.0)
        assert probe.spin_until(lambda: command.get_subscription_count() > 0)
        # refused, each with its reason; nothing changes
        refused = set_parameters(probe, "/rt/planner", speed_limits=[2.0, 1.0])
        assert refused["speed_limits"] == (False, "speed_limits must satisfy 0 <= lower < upper, got (2.0, 1.0)")
        assert set_parameters(probe, "/rt/planner", intervals=0)["intervals"][0] is False
        out_of_memory = set_parameters(probe, "/rt/planner", intervals=10 ** 8)["intervals"]
        assert not out_of_memory[0] and "out of range" in out_of_memory[1]
        read_only = set_parameters(probe, "/rt/planner", playback_rate=10.0)["playback_rate"]
        assert read_only == (False, "Trying to set a read-only parameter: playback_rate.")
        # narrower limits: applied at once, the cached speed is now rejected
        assert set_parameters(probe, "/rt/planner", speed_limits=[0.5, 0.9]) == {"speed_limits": (True, "")}
        command.publish(Float64(data=COARSE_SPEED))
        planner.wait_for_output("belt speed 1.0 m/s is outside the admissible range [0.5, 0.9] m/s", timeout=10.0)
        probe.spin_for(0.5)
        assert solutions == []
        # wider limits and another mesh: the next solve uses it (its own cache key: solved anew)
        intervals = COARSE_INTERVALS + 2
        assert set_parameters(probe, "/rt/planner", speed_limits=[0.5, 2.0], intervals=intervals) == {
            "speed_limits": (True, ""), "intervals": (True, "")}
        planner.wait_for_output(f"parameters changed: {intervals} intervals", timeout=5.0)
        command.publish(Float64(data=COARSE_SPEED))
        assert probe.spin_until(lambda: solutions, timeout=240.0), planner.output()
        measures = dict(zip(solutions[-1].measure_names, solutions[-1].measure_values))
        assert not solutions[-1].from_cache and measures["intervals"] == intervals
    finally:
        assert planner.stop() == 0, planner.output()
