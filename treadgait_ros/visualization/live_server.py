"""A Foxglove WebSocket server (foxglove-sdk) that serves ROS messages as they are recorded:
CDR bytes on channels whose schemas are the ros2msg definitions the bags store, so one layout
works live and on replay. Pure Python: the node that feeds it lives in nodes/live.py.

It binds loopback addresses only unless told otherwise (allow_remote). The last message of a
latched topic (transient local: robot_description, tf_static, gait/solution) is sent again to
each client that subscribes later, so a late or reconnecting client sees the model at once.
"""
from __future__ import annotations

import ipaddress
import socket
import threading

from treadgait_ros.errors import InputError, ResourceError

DEFAULT_PORT = 8765


def check_host(host: str, allow_remote: bool = False) -> str:
    """`host` if every address it names is a loopback one (127.0.0.0/8, ::1), or if
    allow_remote; else InputError saying so."""
    if allow_remote:
        return host
    try:
        addresses = {info[4][0] for info in socket.getaddrinfo(host, None)}
    except (socket.gaierror, UnicodeError) as err:
        raise InputError(f"live view host {host!r} cannot be resolved ({err})") from None
    remote = sorted(a for a in addresses if not ipaddress.ip_address(a.split("%")[0]).is_loopback)
    if remote:
        raise InputError(f"live view host {host!r} is not a loopback address ({', '.join(remote)}): refusing "
                         "to serve other machines unless told so (allow_remote / --allow-remote)")
    return host


class LiveServer:
    """Foxglove WebSocket server on host:port (port 0: any free one; `port` tells which)."""

    def __init__(self, host: str = "127.0.0.1", port: int = DEFAULT_PORT, allow_remote: bool = False,
                 name: str = "treadgait_ros"):
        import foxglove

        self._foxglove = foxglove
        check_host(host, allow_remote)
        if not 0 <= int(port) <= 65535:
            raise InputError(f"live view port must be in [0, 65535], got {port}")
        self._lock = threading.Lock()
        self._channels: dict[str, object] = {}
        self._latched: dict[str, bytes | None] = {}   # topic -> its last message (latched topics)
        self._resend: set[str] = set()
        try:
            self.server = foxglove.start_server(name=name, host=host, port=int(port), server_listener=self)
        except Exception as err:   # the SDK raises its own errors for a port in use or a bad address
            raise ResourceError(f"live view cannot listen on {host}:{port}: {err}") from None
        self.host = host

    @property
    def port(self) -> int:
        """The port the server listens on."""
        return self.server.port

    def add_topic(self, topic: str, type_name: str, definition: str, latched: bool = False) -> None:
        """Advertise a topic of ROS type `pkg/msg/Name` with its ros2msg definition text."""
        schema = self._foxglove.Schema(name=type_name, encoding="ros2msg", data=definition.encode("utf-8"))
        with self._lock:
            self._channels[topic] = self._foxglove.Channel(topic, schema=schema, message_encoding="cdr")
            if latched:
                self._latched[topic] = None

    def log(self, topic: str, data: bytes, time_ns: int) -> None:
        """Send one message's CDR bytes (receive time [ns since epoch]) to the subscribed clients."""
        with self._lock:
            channel = self._channels.get(topic)
            if topic in self._latched:
                self._latched[topic] = bytes(data)
        if channel is not None:
            channel.log(bytes(data), log_time=time_ns)

    def resend_latched(self, time_ns: int) -> None:
        """Send the last message of each latched topic a client subscribed to since the last call
        (call it from a timer: the subscription is complete by then)."""
        with self._lock:
            due = [(self._channels[t], self._latched[t]) for t in self._resend if self._latched.get(t) is not None]
            self._resend.clear()
        for channel, data in due:
            channel.log(data, log_time=time_ns)

    def on_subscribe(self, client, channel) -> None:
        """ServerListener: a client subscribed (server thread): its latched message goes at the next resend."""
        with self._lock:
            if channel.topic in self._latched:
                self._resend.add(channel.topic)

    def on_unsubscribe(self, client, channel) -> None:
        """ServerListener: a client unsubscribed or went away: nothing of ours to undo."""

    def stop(self) -> None:
        """Close the clients' connections and the listening socket."""
        self.server.stop()
