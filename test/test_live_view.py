"""The Foxglove live view and layout: a WebSocket client sees what the planner publishes, with the
bag's schemas; late and vanishing clients break nothing; only loopback unless told; the bundled
layout is the generated one and names only the suite's topics."""
from __future__ import annotations

import json
import socket
import struct
import time

import pytest
import yaml
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from conftest import COARSE_INTERVALS, COARSE_SPEED, REPO, UNEDITED_CONFIG
from ros_env import TOPIC_TYPES, node, probe, requires_msgs  # noqa: F401 (probe: fixture)
from treadgait_ros.cli.main import main as treadgait
from treadgait_ros.errors import InputError
from treadgait_ros.planning import SolutionCache
from treadgait_ros.visualization.foxglove_layout import layout_json, layout_topics
from treadgait_ros.visualization.live_server import check_host

SUBPROTOCOL = "foxglove.sdk.v1"
SERVED = ("/tf", "/joint_states", "/grf/left", "/grf/right", "/robot_description", "/treadmill/belt_speed_cmd")


def test_the_bundled_layout_is_the_generated_one_and_names_only_suite_topics(coarse_gait):
    text = (REPO / "config" / "foxglove" / "treadgait.json").read_text()
    assert text == layout_json(coarse_gait[1])     # regenerate: python -m treadgait_ros.visualization.foxglove_layout
    layout = json.loads(text)
    assert layout["content"]["items"][0]["content"]["panelType"] == "ThreeDee"
    topics = layout_topics(text)
    assert "/robot_description" in topics and "/grf/left_bw" in topics and topics <= set(TOPIC_TYPES)


@pytest.mark.parametrize("host", ["0.0.0.0", "192.0.2.1", "::"])
def test_only_loopback_unless_told(host, capsys):
    with pytest.raises(InputError, match="not a loopback address"):
        check_host(host)
    assert check_host(host, allow_remote=True) == host
    assert check_host("127.0.0.1") == "127.0.0.1" and check_host("localhost") == "localhost"
    assert treadgait(["live", "--host", host]) == 2
    assert "refusing to serve other machines unless told so" in capsys.readouterr().err


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client:
    """A Foxglove WebSocket client: advertised channels, subscriptions, decoded messages."""

    def __init__(self, port: int):
        import websocket

        self.ws = websocket.create_connection(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], timeout=1.0)
        self.channels: dict[str, dict] = {}
        self.subscribed: dict[int, dict] = {}
        self.store = get_typestore(Stores.ROS2_JAZZY)
        self.received: dict[str, list] = {}

    def pump(self, seconds: float) -> None:
        """Read what arrives for a while: advertisements and message data."""
        import websocket

        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            try:
                frame = self.ws.recv()
            except websocket.WebSocketTimeoutException:
                continue
            if isinstance(frame, str):
                for channel in json.loads(frame).get("channels", []):
                    self.channels[channel["topic"]] = channel
            elif frame and frame[0] == 1:   # message data: subscription id, log time, CDR payload
                sub, _ = struct.unpack_from("<IQ", frame, 1)
                channel = self.subscribed[sub]
                msg = self.store.deserialize_cdr(frame[13:], channel["schemaName"])
                self.received.setdefault(channel["topic"], []).append(msg)

    def subscribe(self, topics) -> None:
        subscriptions = []
        for topic in topics:
            channel = self.channels[topic]
            if channel["schemaName"] not in self.store.fielddefs:
                types = get_types_from_msg(channel["schema"], channel["schemaName"])
                self.store.register({k: v for k, v in types.items() if k not in self.store.fielddefs})
            sub = len(self.subscribed) + 1
            self.subscribed[sub] = channel
            subscriptions.append({"id": sub, "channelId": channel["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))

    def close(self) -> None:
        self.ws.close()


@pytest.mark.ros
@requires_msgs
def test_live_view_serves_the_planner_topics_as_published(tmp_path, coarse_gait, probe):
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64, String

    from treadgait_ros.nodes.qos import LATCHED

    settings, _, result = coarse_gait
    cache = tmp_path / "cache"
    SolutionCache(cache, settings).put(COARSE_SPEED, result.half, result.measures)
    port = free_port()
    params = tmp_path / "planner.yaml"
    params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
        "intervals": COARSE_INTERVALS, "cache_folder": str(cache), "warmup_speed": COARSE_SPEED,
        "gait_config": str(UNEDITED_CONFIG),
        "live_view": True, "live_port": port}}}))
    planner = node("planner", tmp_path, "--params-file", str(params))
    descriptions = probe.subscribe(String, "/robot_description", LATCHED)
    joints = probe.subscribe(JointState, "/joint_states")
    command = probe.node.create_publisher(Float64, "/treadmill/belt_speed_cmd", 10)
    try:
        planner.wait_for_output(f"live view on ws://127.0.0.1:{port}", timeout=30.0)
        planner.wait_for_output(f"playing {COARSE_SPEED:.3f} m/s", timeout=30.0)
        client = Client(port)
        deadline = time.monotonic() + 15.0
        while not set(SERVED) <= set(client.channels) and time.monotonic() < deadline:
            command.publish(Float64(data=COARSE_SPEED))
            probe.spin_for(0.2)
            client.pump(0.3)
        assert set(SERVED) <= set(client.channels), sorted(client.channels)
        assert all(c["encoding"] == "cdr" and c["schemaEncoding"] == "ros2msg" for c in client.channels.values())
        assert client.channels["/joint_states"]["schemaName"] == "sensor_msgs/msg/JointState"
        client.subscribe(SERVED)
        for _ in range(10):
            command.publish(Float64(data=COARSE_SPEED))
            probe.spin_for(0.1)
            client.pump(0.2)
        assert probe.spin_until(lambda: descriptions and len(joints) > 20)
        got = client.received
        assert [m.data for m in got["/robot_description"]] == [descriptions[0].data]  # the latched one, once
        assert got["/treadmill/belt_speed_cmd"] and all(m.data == COARSE_SPEED for m in got["/treadmill/belt_speed_cmd"])
        assert {len(m.transforms) for m in got["/tf"]} and got["/grf/left"] and got["/grf/right"]
        on_ros = {(m.header.stamp.sec, m.header.stamp.nanosec): list(m.position) for m in joints}
        live = {(m.header.stamp.sec, m.header.stamp.nanosec): list(m.position) for m in got["/joint_states"]}
        common = set(on_ros) & set(live)
        assert len(common) > 5 and all(on_ros[k] == live[k] for k in common)   # the same messages, bit for bit
        # a client that vanishes breaks nothing; one that comes late gets the latched messages
        client.ws.sock.close()
        late = Client(port)
        late.pump(1.0)
        late.subscribe(["/robot_description", "/tf_static"])
        late.pump(1.5)
        assert [m.data for m in late.received["/robot_description"]] == [descriptions[0].data]
        assert late.received["/tf_static"] and late.received["/tf_static"][0].transforms
        before = len(joints)
        assert probe.spin_until(lambda: len(joints) > before + 10) and planner.running()
        # while a solve runs, the live view keeps playing
        late.subscribe(["/joint_states"])
        command.publish(Float64(data=1.1))       # not cached: solved (warm, from 1.0 m/s)
        planner.wait_for_output("solving 1.100 m/s", timeout=20.0)
        late.received.pop("/joint_states", None)
        late.pump(1.0)
        assert len(late.received.get("/joint_states", [])) > 30   # of 50 Hz
        assert "solving 1.100" in planner.output() and "solved 1.100" not in planner.output()
        late.close()
    finally:
        assert planner.stop() == 0, planner.output()


@pytest.mark.ros
@requires_msgs
def test_planner_refuses_a_remote_live_view_unless_told(tmp_path):
    planner = node("planner", tmp_path, "-p", "live_view:=true", "-p", "live_host:=0.0.0.0")
    assert planner.wait(30.0) == 2
    assert "planner: error: live view host '0.0.0.0' is not a loopback address" in planner.output()
