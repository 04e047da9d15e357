"""Start, spin and stop a node the same way in every console script.

create() turns a bad parameter or model (TreadgaitError) into one line on stderr and exit
code 2; spin_while() and the planner's executor (inside quiet_shutdown()) stop quietly on
Ctrl-C, SIGTERM (rclpy's handler) or a context that shut down while spinning.
"""
from __future__ import annotations

import sys
from collections.abc import Callable
from contextlib import contextmanager

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException

from treadgait_ros.errors import TreadgaitError
from treadgait_ros.nodes import use_loopback_defaults


@contextmanager
def quiet_shutdown():
    """End a spin silently when asked to stop: Ctrl-C, SIGTERM, or any error raised once the
    context has shut down (the wait set's complaint about it); other errors propagate."""
    try:
        yield
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise


def create(name: str, factory: Callable, args=None):
    """rclpy.init(args) and factory(); None (after printing why) when the node cannot start."""
    use_loopback_defaults()
    rclpy.init(args=args)
    try:
        return factory()
    except TreadgaitError as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return None


def spin_while(node, keep_going: Callable[[], bool], timeout_sec: float = 0.1) -> None:
    """Spin node until keep_going() is false or the process is asked to stop."""
    with quiet_shutdown():
        while rclpy.ok() and keep_going():
            rclpy.spin_once(node, timeout_sec=timeout_sec)


def flush(publishers, timeout_s: float = 2.0) -> None:
    """Wait (at most timeout_s each) until every subscriber acknowledged what these reliable
    publishers sent, so the last messages are not lost when the node goes away. Nothing to
    wait for once interrupted (the context is shut down)."""
    if not rclpy.ok():
        return
    for publisher in publishers:
        if publisher is not None:
            publisher.wait_for_all_acked(Duration(seconds=timeout_s))


def close(node) -> None:
    """Destroy node and shut rclpy down (idempotent)."""
    node.destroy_node()
    rclpy.try_shutdown()
