"""The protocol node in its own process: schedule -> commands (recorded by the recorder), services, bad input."""
from __future__ import annotations

import struct

import pytest
from rosbags.rosbag2 import Reader as RosbagsReader

from ros_env import MSGS_PREFIX, VENV_BIN, Probe, node, probe, requires_msgs  # noqa: F401 (probe: fixture)
from treadgait_ros.protocols.schedule import schedule_from_dict
from treadgait_ros.recording.typedefs import MessageDefinitions

pytestmark = [pytest.mark.ros, requires_msgs]

RAMPED = {"name": "ramped", "start_speed": 0.6, "repeats": 2,
          "stages": [{"speed": 1.0, "duration": 1.5, "ramp": 1.0}, {"speed": 1.4, "duration": 1.0, "ramp": 0.5}]}


def write_schedule(tmp_path, document: dict | str):
    """A schedule file in tmp_path."""
    import yaml

    path = tmp_path / "schedule.yaml"
    path.write_text(document if isinstance(document, str) else yaml.safe_dump(document))
    return path


def test_protocol_to_recorder_commands_follow_the_schedule(tmp_path):
    schedule = schedule_from_dict(RAMPED)
    recorder = node("recorder", tmp_path, "-p", f"output:={tmp_path / 'bag'}", "-p", "flush_period:=0.2")
    recorder.wait_for_output("recording /treadmill/belt_speed_cmd, /treadmill/protocol_status into")
    protocol = node("protocol", tmp_path, "-p", f"schedule_file:={write_schedule(tmp_path, RAMPED)}",
                    "-p", "exit_on_finish:=true", "-p", "publish_rate:=50.0", "-p", "autostart:=false")
    try:
        recorder.wait_for_output("recording /treadmill/protocol_status [treadgait_msgs/msg/ProtocolStatus]")
        recorder.wait_for_output("recording /treadmill/belt_speed_cmd [std_msgs/msg/Float64]")
        # start once the recorder listens to both topics, so it sees the whole schedule
        client = Probe()
        try:
            assert client.trigger("/treadmill/protocol/start").success
        finally:
            client.close()
        assert protocol.wait(20.0) == 0, protocol.output()
        assert "schedule 'ramped' finished at t = 5.000 s" in protocol.output()
    finally:
        assert recorder.stop() == 0, recorder.output()

    store = MessageDefinitions([MSGS_PREFIX, VENV_BIN.parent])
    store.get("treadgait_msgs/msg/ProtocolStatus")
    commands, statuses = [], []
    with RosbagsReader(tmp_path / "bag") as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == {
            "/treadmill/belt_speed_cmd": "std_msgs/msg/Float64",
            "/treadmill/protocol_status": "treadgait_msgs/msg/ProtocolStatus"}
        for connection, stamp, raw in reader.messages():
            if connection.msgtype == "std_msgs/msg/Float64":
                commands.append((stamp * 1e-9, struct.unpack("<d", raw[4:12])[0]))
            else:
                statuses.append((stamp * 1e-9, store.typestore.deserialize_cdr(raw, connection.msgtype)))
    running = [s for _, s in statuses if s.state == 1]
    assert statuses[0][1].state == 0 and statuses[-1][1].state == 3     # IDLE first, FINISHED last
    assert {s.repeat_index for s in running} == {0, 1} and {s.stage_index for s in running} == {0, 1}
    # every command is the one of its tick's status, and that is the schedule at the status's protocol time
    assert [v for _, v in commands] == [s.belt_speed for s in running]
    for status in running:
        assert status.belt_speed == pytest.approx(schedule.belt_speed(status.elapsed), abs=1e-12)
        assert status.total_duration == pytest.approx(5.0) and status.schedule_name == "ramped"
    # protocol time is wall-clock time (stamps are the protocol's clock), sampled without gaps
    stamps = [s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in running]
    elapsed = [s.elapsed for s in running]
    assert max(abs((e - elapsed[0]) - (t - stamps[0])) for e, t in zip(elapsed, stamps)) < 0.02
    assert elapsed[0] < 0.1 and elapsed[-1] > 4.9 and max(b - a for a, b in zip(elapsed, elapsed[1:])) < 0.25
    speeds = [v for _, v in commands]
    assert speeds[0] == pytest.approx(0.6, abs=0.05) and speeds[-1] == pytest.approx(1.4)
    assert {round(v, 9) for v in speeds} >= {1.0, 1.4}     # the plateaus are commanded exactly


def test_services_start_pause_resume_stop(tmp_path, probe):
    from std_msgs.msg import Float64

    path = write_schedule(tmp_path, {"start_speed": 0.5, "stages": [{"speed": 1.5, "duration": 20, "ramp": 10}]})
    protocol = node("protocol", tmp_path, "-p", f"schedule_file:={path}", "-p", "autostart:=false")
    try:
        commands = probe.subscribe(Float64, "/treadmill/belt_speed_cmd")
        reply = probe.trigger("/treadmill/protocol/pause", idempotent=True)  # nothing to pause
        assert reply.message == "cannot pause: protocol is IDLE"
        probe.spin_for(0.5)
        assert commands == []                                  # idle: no commands
        assert probe.trigger("/treadmill/protocol/start").success
        assert probe.spin_until(lambda: len(commands) >= 10)
        reply = probe.trigger("/treadmill/protocol/pause")
        assert reply.success and reply.message.startswith("paused at t = ")
        probe.spin_for(0.3)
        held = len(commands)
        probe.spin_for(0.5)
        assert len(commands) > held and len({round(m.data, 12) for m in commands[held:]}) == 1   # speed held
        assert probe.trigger("/treadmill/protocol/resume").success
        probe.spin_for(0.5)
        assert commands[-1].data > commands[held].data          # ramping again
        assert probe.trigger("/treadmill/protocol/stop").success
        probe.spin_for(0.3)
        stopped = len(commands)
        probe.spin_for(0.5)
        assert len(commands) == stopped                          # stopped: no more commands
        assert not probe.trigger("/treadmill/protocol/resume").success
        assert protocol.running()
    finally:
        assert protocol.stop() == 0


@pytest.mark.parametrize(
    ("document", "expected"),
    [
        ({"stages": [{"speed": 1.0, "duration": 5}, {"speed": 1.2, "duration": 2, "ramp": 3}]},
         "stage 1: field 'ramp' = 3.0 s is longer than its duration 2.0 s"),
        ({"stages": [{"speed": 1.0, "duration": 5}, {"speed": 2.5, "duration": 5}]},   # the planner would reject it
         "stage 1: field 'speed' = 2.5 m/s is outside the admissible range [0.5, 2.0] m/s"),
        ("stages: [{speed: .nan, duration: 5}]\n", "stage 0: field 'speed' must be finite"),
    ],
    ids=["ramp", "speed-limit", "nan"],
)
def test_malformed_schedule_exits_2_naming_stage_and_field(tmp_path, document, expected):
    protocol = node("protocol", tmp_path, "-p", f"schedule_file:={write_schedule(tmp_path, document)}")
    assert protocol.wait(20.0) == 2
    lines = protocol.output().strip().splitlines()
    assert lines[-1].startswith("protocol: error:") and expected in lines[-1]
    assert "Traceback" not in protocol.output()


def test_missing_schedule_file_and_mistyped_parameter_are_named(tmp_path):
    protocol = node("protocol", tmp_path, "-p", "schedule_file:=no_such_schedule.yaml")
    assert protocol.wait(20.0) == 2
    assert "parameter 'schedule_file' = 'no_such_schedule.yaml': no such file" in protocol.output()
    protocol = node("protocol", tmp_path, "-p", "publish_rate:=20", name="typed")
    assert protocol.wait(20.0) == 2
    assert "protocol: error: parameter 'publish_rate':" in protocol.output() and "DOUBLE" in protocol.output()
