"""The callback guard: an internal error in a callback is logged, counted and survived.

The error is real, not mocked: a vision model file whose JSON asks for 2**50 time steps per
window loads (every check passes) but makes `predict` raise MemoryError on every window.
"""
import asyncio
import inspect
import json
import sys
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from ros_harness import CONFIG, NodeProcess, RosProbe, refined_messages

from avar_msgs.msg import SkeletonStamped
from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.stamps import NS_PER_S
from avar_ros.core.vision.model_file import config_path, save_model
from avar_ros.ros import qos, topics
from avar_ros.ros.guard import CallbackGuard

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'core' / 'vision'))
from vision_helpers import random_model  # noqa: E402

PACE = 0.01


@pytest.fixture(scope='module')
def raising_model(tmp_path_factory):
    """A valid conf1 model file whose n_frames (2**50) makes every prediction raise."""
    path = tmp_path_factory.mktemp('vision') / 'vision_raising.npz'
    save_model(path, random_model('conf1', seed=5))
    header = json.loads(config_path(path).read_text())
    header['n_frames'] = 2 ** 50
    config_path(path).write_text(json.dumps(header))
    return path


class Lines:
    """A logger that keeps its lines (the guard only calls `error`)."""

    def __init__(self):
        self.lines = []

    def error(self, text):
        self.lines.append(text)


def test_guard_counts_every_error_logs_each_reason_once_per_period_and_holds_error():
    logger = Lines()
    guard = CallbackGuard(logger, log_period=60.0, hold=60.0)

    def divide(x):
        return 1 / x

    guarded = guard.wrap(divide)
    assert guarded(4) == 0.25 and guard.errors == 0 and guard.status() is None
    assert [guarded(0) for _ in range(3)] == [None] * 3
    assert guard.wrap(divide, fallback=lambda x: -1)(0) == -1
    guard.wrap(lambda: [][1])()
    assert guard.errors == 5
    assert len(logger.lines) == 2  # ZeroDivisionError of divide, IndexError of the lambda
    assert 'Traceback' in logger.lines[0] and 'ZeroDivisionError' in logger.lines[0]
    level, why = guard.status()
    assert level == DiagnosticStatus.ERROR and 'IndexError' in why
    assert guarded.__name__ == 'divide'  # rclpy inspects the signature of what it is given


def test_a_guarded_coroutine_function_stays_one_and_is_guarded():
    guard = CallbackGuard(Lines())

    async def answer(request, response):
        return response + 1 / request

    guarded = guard.wrap(answer, fallback=lambda request, response: response)
    assert inspect.iscoroutinefunction(guarded)  # rclpy awaits only coroutine functions
    assert asyncio.run(guarded(2, 1)) == 1.5
    assert asyncio.run(guarded(0, 1)) == 1 and guard.errors == 1


def test_guard_error_level_falls_back_after_the_hold():
    guard = CallbackGuard(Lines(), hold=0.0)
    guard.wrap(lambda: 1 / 0)()
    assert guard.errors == 1 and guard.status() is None


@pytest.mark.ros
def test_vision_node_goes_on_when_predict_raises(domain_id, raising_model):
    stamps, joints = PoseRefiner().refine_sequence(generate_clip('wipe', seed=3, duration=5.0))
    stamps = stamps - stamps[0] + 1_765_800_000 * NS_PER_S  # int ns, December 2026
    args = ['--params-file', str(CONFIG / 'vision_classifier.yaml'),
            '-p', f'model_path:={raising_model}', '-p', 'hop:=1.0']
    with NodeProcess('vision_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        publisher = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON,
                                                qos.SENSOR)
        assert probe.wait_for_subscribers(publisher), node.output()
        probe.spin_for(0.3)
        messages = refined_messages(stamps, joints)
        probe.publish_paced(publisher, messages, PACE)

        def status():
            return diagnostics[-1].status[0] if diagnostics else None

        windows = 3  # 5 s of frames, 2 s windows every 1 s
        assert probe.spin_until(lambda: status() and _value(status(), 'callback_errors') ==
                                windows and _value(status(), 'frames_in') == len(messages),
                                10.0), (status(), node.output())
        assert status().level == DiagnosticStatus.ERROR
        assert 'MemoryError' in status().message
        assert node.alive()
        log = node.output()
        assert log.count('Traceback') == 1, log  # one reason, logged once per 5 s
        assert 'VisionNode.skeleton_callback: MemoryError' in log
    assert node.process.returncode == 0, node.output()


def _value(status, key) -> int:
    return int({kv.key: kv.value for kv in status.values}.get(key, -1))
