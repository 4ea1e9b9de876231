"""audio_node on sim time: plain text is stamped with its clock, and a clock jump is counted."""
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from ros_harness import CONFIG, NodeProcess, RosProbe
from std_msgs.msg import String

from avar_msgs.msg import ActivityProbabilities
from avar_ros.core.stamps import NS_PER_S
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import ns_to_stamp, stamp_to_ns

pytestmark = pytest.mark.ros
EPOCH = 1_765_800_000 * NS_PER_S + 123_456_789  # int ns, odd nanoseconds


def test_text_follows_sim_time_back_and_the_jump_is_counted(domain_id):
    args = ['--params-file', str(CONFIG / 'audio_classifier.yaml'), '-p', 'use_sim_time:=true',
            '-p', 'text_topic_enabled:=true']
    with NodeProcess('audio_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 50)
        clock = probe.node.create_publisher(Clock, topics.CLOCK, 10)
        text = probe.node.create_publisher(String, topics.SPEECH_TEXT, qos.RESULTS)
        assert probe.wait_for_subscribers(text, timeout=40.0) and probe.wait_for_subscribers(
            clock), node.output()

        sim = [0]  # the sim time the probe publishes, advanced 0.1 s every 0.1 s

        def tick():
            sim[0] += NS_PER_S // 10
            clock.publish(Clock(clock=ns_to_stamp(sim[0])))
        probe.node.create_timer(0.1, tick)

        def say_at(stamp):
            """Move sim time to `stamp`, then say a line; return the stamp of its result."""
            sim[0] = stamp - NS_PER_S // 10
            probe.spin_for(0.55)  # the node's clock follows /clock
            count, said = len(out), sim[0]
            text.publish(String(data='now I stir the soup'))
            assert probe.spin_until(lambda: len(out) > count, 10.0), node.output()
            heard = stamp_to_ns(out[-1].header.stamp)
            assert said - NS_PER_S // 5 <= heard <= said + NS_PER_S // 5, (heard, said)
            return heard

        def jumps():
            """The node's last reported clock_jumps count (None before its first report)."""
            status = [s for a in diagnostics for s in a.status if s.name == 'audio_classifier']
            return int({kv.key: kv.value for kv in status[-1].values}['clock_jumps']) \
                if status else None

        assert say_at(EPOCH) > EPOCH
        diagnostics.clear()
        assert probe.spin_until(lambda: jumps() is not None, 5.0)
        before = jumps()
        back = EPOCH - 3600 * NS_PER_S  # the recording started over an hour earlier
        assert back < say_at(back) < EPOCH
        top = max(range(len(out[-1].labels)), key=lambda i: out[-1].probabilities[i])
        assert out[-1].labels[top] == 'stir'
        assert probe.spin_until(lambda: jumps() == before + 1, 5.0), (before, jumps())
        assert node.alive()
