"""Test harness: installed node executables as processes, and an rclpy probe node, over real DDS.

Each test gets its own ROS_DOMAIN_ID (see `conftest.domain_id`), and scripts/env.sh keeps all
traffic on 127.0.0.1 and shared memory.
"""
import os
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor

from avar_msgs.msg import SkeletonStamped
from avar_ros.core.share import share_path
from avar_ros.core.vision.model_file import load_model
from avar_ros.core.vision.window import SlidingWindows
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp

ROOT = Path(__file__).resolve().parents[1]
INSTALL_LIB = ROOT / 'install' / 'avar_ros' / 'lib' / 'avar_ros'
CONFIG = ROOT / 'config'


def executable(name: str) -> Path:
    """Return the installed executable `name` (fails the test when the install tree lacks it)."""
    path = INSTALL_LIB / name
    assert path.is_file(), f'{path} missing: run scripts/setup.sh (colcon build) first'
    return path


def installed_window_ends(stamps, joints) -> list:
    """Ends (int ns) of the windows vision_node classifies from refined `stamps`, `joints`.

    Cut by the core with the installed default model's durations; skipped windows left out.
    """
    model = load_model(share_path('models', 'vision_default.npz'))
    windows = SlidingWindows(model.window_duration, model.hop).windows(stamps, joints)
    return [w.end for w in windows if w.skip_reason is None]


def refined_messages(stamps, joints) -> list:
    """Return 3D SkeletonStamped messages of refined skeletons `joints` at `stamps` (int ns)."""
    out = []
    for stamp, skeleton in zip(stamps, joints):
        msg = SkeletonStamped(is_3d=True, skeleton=array_to_skeleton(skeleton))
        msg.header.stamp = ns_to_stamp(stamp)
        out.append(msg)
    return out


class NodeProcess:
    """An installed node executable running as its own process on a given ROS domain."""

    def __init__(self, name: str, domain_id: int, ros_args=(), args=()):
        """Start `install/avar_ros/lib/avar_ros/<name> args --ros-args ros_args`."""
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED='1')
        self.log = tempfile.NamedTemporaryFile('w+', prefix=f'{name}_', suffix='.log',
                                               delete=False)
        command = [str(executable(name)), *args]
        if ros_args:
            command += ['--ros-args', *ros_args]
        self.process = subprocess.Popen(command, env=env, stdout=self.log,
                                        stderr=subprocess.STDOUT)

    def alive(self) -> bool:
        """Whether the process still runs."""
        return self.process.poll() is None

    def output(self) -> str:
        """Everything the process printed so far."""
        self.log.flush()
        return Path(self.log.name).read_text(errors='replace')

    def stop(self, timeout: float = 10.0) -> int:
        """Send SIGINT (Ctrl-C), wait, kill if needed; return the exit code."""
        if self.alive():
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode

    def __enter__(self):
        """Return self; the process already runs."""
        return self

    def __exit__(self, *exc):
        """Stop the process."""
        self.stop()
        return False


class RosProbe:
    """An rclpy node in its own context on `domain_id`, for publishing and collecting in tests."""

    def __init__(self, domain_id: int, name: str = 'test_probe'):
        """Create the context, node and executor."""
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def collect(self, msg_type, topic: str, qos=10) -> list:
        """Subscribe to `topic`; return the list that received messages are appended to."""
        received = []
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def spin_for(self, seconds: float) -> None:
        """Process callbacks for `seconds`."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(end - time.monotonic(), 0)))

    def publish_paced(self, publisher, messages, period: float) -> None:
        """Publish `messages` one every `period` seconds, processing callbacks in between."""
        for msg in messages:
            publisher.publish(msg)
            self.spin_for(period)

    def spin_until(self, predicate, timeout: float) -> bool:
        """Process callbacks until `predicate()` is true or `timeout` seconds passed."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def wait_for_subscribers(self, publisher, count: int = 1, timeout: float = 15.0) -> bool:
        """Spin until `publisher` has matched `count` subscriptions."""
        return self.spin_until(lambda: publisher.get_subscription_count() >= count, timeout)

    def wait_for_publishers(self, topic: str, count: int = 1, timeout: float = 15.0) -> bool:
        """Spin until `topic` has `count` publishers."""
        return self.spin_until(lambda: self.node.count_publishers(topic) >= count, timeout)

    def close(self) -> None:
        """Destroy the node and shut the context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def __enter__(self):
        """Return self."""
        return self

    def __exit__(self, *exc):
        """Close the probe."""
        self.close()
        return False
