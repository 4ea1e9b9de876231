"""sensor_sim_node as an installed process over Fast DDS: what a subscriber receives, and when."""
import time

import numpy as np
import pytest
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import GroundTruth, SkeletonArray, Transcript
from avar_ros.core.data.rosbag import write_bag
from avar_ros.core.data.synthetic import generate_session
from avar_ros.ros import topics
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.ros.conversions import skeleton_to_array, stamp_to_ns

pytestmark = pytest.mark.ros
PARAMS = ['--params-file', str(CONFIG / 'sensor_sim.yaml')]
RATE = 2.0
# best effort like qos.SENSOR, deeper so that a busy test process drops nothing
BEST_EFFORT = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT,
                         history=HistoryPolicy.KEEP_LAST, depth=500)
RELIABLE = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                      depth=500)


@pytest.fixture(scope='module')
def session():
    """A short synthetic session: one 3 s segment with one line inside it."""
    return generate_session(2, segments=1, segment_duration=(3.0, 3.0), transition=(0.5, 0.5),
                            speech_rate=1.0, neutral_rate=0.0, contradiction_rate=0.0)


def _replay(domain_id, recording, extra=()):
    """Run sensor_sim on `recording`; return (frames, arrival times, transcripts, truth, rc)."""
    with RosProbe(domain_id) as probe:
        frames, arrivals = [], []
        probe.node.create_subscription(
            SkeletonArray, topics.OPENPOSE_SKELETONS,
            lambda m: (frames.append(m), arrivals.append(time.monotonic())), BEST_EFFORT)
        transcripts = probe.collect(Transcript, topics.SPEECH_TRANSCRIPT, RELIABLE)
        truth = probe.collect(GroundTruth, topics.GROUND_TRUTH, RELIABLE)
        node = NodeProcess('sensor_sim_node', domain_id, ros_args=PARAMS + [
            '-p', f'recording:={recording}', '-p', f'rate:={RATE}', '-p', 'start_delay:=2.5',
            *extra])
        with node:
            probe.spin_until(lambda: not node.alive(), timeout=20.0)
            probe.spin_for(0.3)
            rc = node.process.wait(5)
        return frames, np.array(arrivals), transcripts, truth, rc, node.output()


def test_replays_every_frame_at_the_recorded_rate_then_exits(domain_id, session, tmp_path):
    session.save(tmp_path / 'session.npz')
    frames, arrivals, transcripts, truth, rc, log = _replay(domain_id, tmp_path / 'session.npz')
    assert rc == 0, log
    assert len(truth) == len(session), f'{len(truth)} ground truth messages\n{log}'
    assert len(frames) >= 0.9 * len(session), f'{len(frames)} of {len(session)} frames'
    stamps = np.array([stamp_to_ns(m.header.stamp) for m in truth])
    # integer nanoseconds: start + the recorded offset / rate, exactly
    np.testing.assert_array_equal(stamps - stamps[0],
                                  seconds_to_ns((session.stamps - session.stamps[0]) / RATE))
    assert [m.label for m in truth] == list(session.labels)
    wall = arrivals[-1] - arrivals[0]  # shared 2-core CI machine: allow scheduling slack
    assert wall == pytest.approx(session.duration / RATE, rel=0.25), f'{wall:.2f} s'
    first = frames[0]
    index = int(np.flatnonzero(stamps == stamp_to_ns(first.header.stamp))[0])
    got = np.array([skeleton_to_array(s) for s in first.skeletons]).reshape(-1, 25, 4)
    assert np.allclose(got, session.frames[index], atol=1e-6)
    assert first.model == 'BODY_25' and first.is_3d and first.header.frame_id == 'camera'


def test_transcripts_are_stamped_at_the_mapped_utterance_times(domain_id, session, tmp_path):
    session.save(tmp_path / 'session.npz')
    _, _, transcripts, truth, rc, log = _replay(domain_id, tmp_path / 'session.npz')
    assert rc == 0 and len(transcripts) == len(session.utterances) == 1, log
    t0 = session.stamps[0]
    start = stamp_to_ns(truth[0].header.stamp)  # the first frame is at the replay start
    (u,), (msg,) = session.utterances, transcripts
    assert msg.text == u.text
    assert stamp_to_ns(msg.header.stamp) - start == seconds_to_ns(max(u.end - t0, 0.0) / RATE)
    assert stamp_to_ns(msg.start) - start == seconds_to_ns(max(u.start - t0, 0.0) / RATE)


def test_replays_a_rosbag_and_refuses_a_missing_recording(domain_id, session, tmp_path):
    write_bag(tmp_path / 'session.mcap', session)
    _, _, transcripts, truth, rc, log = _replay(domain_id, tmp_path / 'session.mcap')
    assert rc == 0 and len(truth) == len(session) and len(transcripts) == 1, log
    _, _, _, _, rc, log = _replay(domain_id, tmp_path / 'missing.npz')
    assert rc != 0 and 'missing.npz' in log
