"""The whole pipeline as installed executables over Fast DDS, on a short generated session."""
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from ros_harness import installed_window_ends

from avar_ros.cli.pipeline import run_pipeline, scored
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.scoring import accuracy
from avar_ros.core.stamps import NS_PER_S
from avar_ros.ros.conversions import stamp_to_ns

pytestmark = pytest.mark.ros
# s, median last frame of a window -> /avar/activity: `avar bench pipeline` measures 6 ms at 1x
# on an idle machine; 25 times that leaves room for a loaded one (with a soak running beside it
# on 2 shared cores the all-in-one once took 0.7 s) and still fails a window published a hop late
LATENCY_BOUND = 0.15


def expected_window_count(session):
    """Windows the core cuts from the refined session with the installed model's durations."""
    return len(installed_window_ends(*PoseRefiner().refine_sequence(session)))


def test_every_window_gets_an_activity_in_order_stamped_right_and_better_than_chance(
        domain_id, monkeypatch, tmp_path):
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain_id))
    session = generate_session(11, duration=24.0)
    recording = tmp_path / 'session.npz'
    session.save(recording)
    # in a namespace, as on a robot with two cameras (`avar demo --namespace kitchen`)
    run = run_pipeline(str(recording), rate=1.0, namespace='kitchen')

    activities = [m for _, m in run.activities]
    assert len(activities) >= 8, len(activities)
    assert len(activities) == len(run.vision)
    ends = [stamp_to_ns(m.header.stamp) for m in activities]
    assert ends == sorted(ends) and len(set(ends)) == len(ends)
    assert set(ends) == set(run.vision)
    # sensor_sim stamps from the wall clock: epoch-scale seconds with arbitrary nanoseconds
    assert min(ends) > 1_700_000_000 * NS_PER_S
    frames = set(run.raw) | set(run.refined)
    for msg in activities:
        end, start = stamp_to_ns(msg.header.stamp), stamp_to_ns(msg.vision.window_start)
        assert (msg.vision.header.stamp.sec, msg.vision.header.stamp.nanosec) == (
            msg.header.stamp.sec, msg.header.stamp.nanosec)
        assert 0.5 * NS_PER_S < end - start <= 5 * NS_PER_S
        # exactly the stamps of the window's last and first frames, through four nodes
        assert end in frames and start in frames
        assert abs(sum(msg.probabilities) - 1.0) < 1e-4
        assert msg.label in list(msg.labels) + ['unknown']
        assert msg.used_audio == bool(msg.audio.labels)
        if msg.used_audio:  # the utterance's end, through audio_node and fusion
            assert stamp_to_ns(msg.audio.header.stamp) in run.transcripts
            assert stamp_to_ns(msg.audio.header.stamp) <= end
    # every audio answer carries its utterance's end and start, exactly
    assert run.audio_answers and set(run.audio_answers) <= set(run.transcripts)
    assert any(msg.used_audio for msg in activities)
    # the RViz markers of the refined skeletons, stamped with their frames
    assert len(run.markers) >= 0.5 * len(run.refined) and set(run.markers) <= frames

    assert run.diagnostics.keys() >= {f'kitchen/{n}' for n in (
        'pose_refiner', 'vision_classifier', 'audio_classifier', 'fusion', 'markers')}

    rows = scored(run)
    truth = [t for _, _, t, _ in rows]
    fused = accuracy([m.label for _, m, _, _ in rows], truth)
    chance = 1 / len(activities[0].labels)
    assert fused > chance + 0.25, (fused, truth, [m.label for m in activities])
    assert np.median([lat for *_, lat in rows]) < LATENCY_BOUND


def test_all_in_one_executable_serves_the_same_topics(domain_id, monkeypatch, tmp_path):
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain_id))
    recording = tmp_path / 'session.npz'
    session = generate_session(12, duration=16.0)
    session.save(recording)
    run = run_pipeline(str(recording), rate=1.0, all_in_one=True)
    activities = [m for _, m in run.activities]
    expected = expected_window_count(session)
    # best effort: a frame lost at the start shifts the hop schedule and can cost the last window
    assert expected - 1 <= len(activities) <= expected and len(activities) == len(run.vision)
    ends = [stamp_to_ns(m.header.stamp) for m in activities]
    assert ends == sorted(ends) and set(ends) == set(run.vision)
    assert all(end in run.refined for end in ends)
    assert run.markers and set(run.markers) <= set(run.raw) | set(run.refined)
    assert run.audio >= 1 and any(m.used_audio for m in activities)
    rows = scored(run)
    fused = accuracy([m.label for _, m, _, _ in rows], [t for _, _, t, _ in rows])
    assert fused > 1 / len(activities[0].labels) + 0.25, fused
    assert np.median([lat for *_, lat in rows]) < LATENCY_BOUND
    nodes = {'pose_refiner', 'vision_classifier', 'audio_classifier', 'fusion', 'markers'}
    assert run.diagnostics.keys() >= nodes
    for node in nodes:
        assert run.diagnostics[node]['callback_errors'] == '0', node
        assert run.levels[node] == DiagnosticStatus.OK, (node, run.diagnostics[node])
    # every frame sent was received or counted missing from the stamp gaps (those the
    # generator dropped on purpose plus those lost on the way to a busy process)
    refiner = run.diagnostics['pose_refiner']
    lost = int(refiner['frames_missing']) - _gaps(session)
    assert int(refiner['frames_in']) + lost == len(session), refiner


def _gaps(session) -> int:
    """Frames the generator dropped (stamp gaps against 30 fps), as the refiner counts them."""
    steps = np.diff(session.stamps)
    return int(sum(max(round(s * 30) - 1, 0) for s in steps if s <= 1.0))
