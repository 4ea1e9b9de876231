"""Two pipelines in two namespaces on one ROS domain, with the installed parameter files.

/left runs the four separate executables, /right the all-in-one; each replays its own
recording (its own camera frame_id) and must answer only its own stream.
"""
import pytest
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import GetParameters
from ros_harness import NodeProcess, RosProbe, installed_window_ends

from avar_msgs.msg import Activity, ActivityProbabilities, Transcript
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.share import share_path
from avar_ros.nodes import PIPELINE, SIMULATOR
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import stamp_to_ns

pytestmark = pytest.mark.ros
INSTALLED = share_path('config')


def window_count(session):
    """Windows the core cuts from the refined session with the installed model's durations."""
    return len(installed_window_ends(*PoseRefiner().refine_sequence(session)))


def test_two_namespaced_pipelines_on_one_domain_answer_only_their_own_stream(
        domain_id, tmp_path):
    sessions = {'left': generate_session(21, duration=10.0),
                'right': generate_session(22, duration=12.0)}
    custom = tmp_path / 'pose_refiner.yaml'  # a customised copy reaches the namespaced node
    custom.write_text((INSTALLED / 'pose_refiner.yaml').read_text().replace(
        'smoothing_duration: 0.15', 'smoothing_duration: 0.1'))
    left = [NodeProcess(exe, domain_id, ['-r', '__ns:=/left', '--params-file', str(
        custom if exe == 'pose_refiner_node' else INSTALLED / yaml)]) for exe, yaml in PIPELINE]
    right = [NodeProcess('avar_all_node', domain_id, ['-r', '__ns:=/right'] + [
        a for _, yaml in PIPELINE for a in ('--params-file', str(INSTALLED / yaml))])]
    processes = left + right
    try:
        with RosProbe(domain_id) as probe:
            seen = {side: {'activities': probe.collect(Activity, f'/{side}/{topics.ACTIVITY}',
                                                       qos.RESULTS),
                           'audio': probe.collect(ActivityProbabilities,
                                                  f'/{side}/{topics.AUDIO_PROBABILITIES}',
                                                  qos.RESULTS),
                           'transcripts': probe.collect(Transcript,
                                                        f'/{side}/{topics.SPEECH_TRANSCRIPT}',
                                                        qos.RESULTS)}
                    for side in sessions}
            root = probe.collect(Activity, f'/{topics.ACTIVITY}', qos.RESULTS)
            for side in sessions:
                assert probe.spin_until(lambda: probe.node.count_publishers(
                    f'/{side}/{topics.ACTIVITY}') and probe.node.count_subscribers(
                    f'/{side}/{topics.SPEECH_TRANSCRIPT}'), 90.0), [
                        p.output() for p in processes]
            assert _parameter(probe, '/left/pose_refiner', 'smoothing_duration') == 0.1
            assert _parameter(probe, '/right/pose_refiner', 'smoothing_duration') == 0.15
            exe, yaml = SIMULATOR
            for side, session in sessions.items():
                session.save(tmp_path / f'{side}.npz')
                processes.append(NodeProcess(exe, domain_id, [
                    '-r', f'__ns:=/{side}', '--params-file', str(INSTALLED / yaml),
                    '-p', f'recording:={tmp_path / f"{side}.npz"}',
                    '-p', f'frame_id:={side}_camera', '-p', 'wait_for_subscribers:=1',
                    '-p', 'start_delay:=1.0']))
            sims = processes[-2:]
            assert probe.spin_until(lambda: not any(s.alive() for s in sims), 40.0)
            probe.spin_for(1.5)
            for side, session in sessions.items():
                got = seen[side]
                # best effort: a frame lost at the start shifts the hop schedule by a frame,
                # which can cost the last window
                assert window_count(session) - 1 <= len(got['activities']) <= window_count(
                    session), side
                assert {a.header.frame_id for a in got['activities']} == {f'{side}_camera'}
                ends = {stamp_to_ns(t.header.stamp) for t in got['transcripts']}
                assert len(got['transcripts']) == len(session.utterances), side
                assert got['audio'] and {stamp_to_ns(a.header.stamp)
                                         for a in got['audio']} <= ends, side
                fused = [stamp_to_ns(a.audio.header.stamp) for a in got['activities']
                         if a.used_audio]
                assert set(fused) <= ends, side
            assert not root
            assert all(p.alive() for p in processes[:-2])
            # the two streams really overlapped in time
            spans = [(stamp_to_ns(s['activities'][0].header.stamp),
                      stamp_to_ns(s['activities'][-1].header.stamp)) for s in seen.values()]
            assert max(a for a, _ in spans) < min(b for _, b in spans)
    finally:
        for process in processes:
            process.stop()
    assert all(p.process.returncode == 0 for p in processes), [
        (p.process.returncode, p.output()[-2000:]) for p in processes if p.process.returncode]


def _parameter(probe, node: str, name: str):
    client = probe.node.create_client(GetParameters, f'{node}/get_parameters')
    assert probe.spin_until(client.service_is_ready, 30.0), node
    future = client.call_async(GetParameters.Request(names=[name]))
    assert probe.spin_until(future.done, 10.0)
    value = future.result().values[0]
    return value.double_value if value.type == ParameterType.PARAMETER_DOUBLE else \
        value.integer_value
