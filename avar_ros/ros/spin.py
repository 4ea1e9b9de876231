"""The main() of every node: init, build the node, spin, end quietly."""
import faulthandler
import sys
from contextlib import contextmanager

import rclpy
from rclpy._rclpy_pybind11 import RCLError
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor


def run_node(node_class, name: str, args=None, until=None, threads: int = 1) -> None:
    """Run `node_class()` until Ctrl-C, an external shutdown, or the Future `until(node)` is done.

    `threads` > 1 spins a MultiThreadedExecutor, so callbacks in separate callback groups (a
    service that takes a while) run beside the topic callbacks.

    A node that cannot start (ValueError or FileNotFoundError: a missing or corrupt model, an
    unreadable recording) logs why, and the process exits with status 1. A crash in native code
    (the middleware) prints the Python stack of every thread to stderr before the process dies.
    """
    faulthandler.enable()
    rclpy.init(args=args)
    try:
        node = node_class()
    except (ValueError, FileNotFoundError) as err:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {err}')
        rclpy.try_shutdown()
        sys.exit(1)
    try:
        with ending_quietly():
            executor = MultiThreadedExecutor(threads) if threads > 1 else None
            if until is None:
                rclpy.spin(node, executor)
            else:
                rclpy.spin_until_future_complete(node, until(node), executor)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


@contextmanager
def ending_quietly():
    """Swallow what Ctrl-C, an external shutdown or SIGTERM during a wait raise from a spin.

    An RCLError while the context is still up is a real middleware failure and escapes.
    """
    try:
        yield
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        if rclpy.ok():
            raise
