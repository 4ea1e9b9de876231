"""avar_all_node: the pipeline nodes (refiner, vision, audio, fusion, markers) in one process.

For robots that want fewer processes: the five nodes talk over the same topics as the separate
executables. Parameters per node as usual:
`--ros-args --params-file pose_refiner.yaml --params-file vision_classifier.yaml ...`.
They spin on a MultiThreadedExecutor; each node's callbacks stay in that node's own (mutually
exclusive) default callback group, so a long spaCy parse or a vision inference runs beside the
refiner instead of blocking it. A node that cannot start (the fastText model missing, say) is
replaced by a stand-in that reports why on /diagnostics at ERROR; the others run on.
torch is kept out of the process (spaCy would otherwise load it), so the vision node runs its
numpy backend here.
"""
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor

from avar_ros.ros.diagnostics import ERROR, NodeDiagnostics
from avar_ros.ros.guard import GuardedNode

# Two threads: a long callback (a spaCy parse, an inference) holds one, the other serves the rest.
# More only contend for the GIL: with 4 on a loaded 2-core machine the all-in-one lost 1-19 of
# 767 frames per run and its median latency rose to 18-53 ms; with 2 it lost none (15 ms).
THREADS = 2


class NotStarted(GuardedNode):
    """Stands in for a node that could not start: /diagnostics at ERROR, with the reason."""

    def __init__(self, name: str, reason: str):
        """Publish `reason` as the health of node `name`."""
        super().__init__(name)
        self.reason = reason
        self.diagnostics = NodeDiagnostics(self, lambda: (ERROR, f'not started: {reason}', {}))


def build_nodes():
    """Return the five nodes, stand-ins where one cannot start."""
    from avar_ros.nodes import (audio_node, fusion_node, markers_node, pose_refiner_node,
                                vision_node)
    nodes = []
    for module, node_class in ((pose_refiner_node, pose_refiner_node.PoseRefinerNode),
                               (vision_node, vision_node.VisionNode),
                               (audio_node, audio_node.AudioNode),
                               (fusion_node, fusion_node.FusionNode),
                               (markers_node, markers_node.MarkersNode)):
        try:
            nodes.append(node_class())
        except (ValueError, FileNotFoundError, ImportError) as err:
            rclpy.logging.get_logger('avar_all_node').error(
                f'{module.NODE_NAME} cannot start, the other nodes run on: {err}')
            nodes.append(NotStarted(module.NODE_NAME, str(err)))
    return nodes


def main(args=None):
    """Build the five nodes, spin them until Ctrl-C or shutdown; exit 1 when none started."""
    sys.modules.setdefault('torch', None)
    rclpy.init(args=args)
    nodes = build_nodes()
    if all(isinstance(node, NotStarted) for node in nodes):
        rclpy.logging.get_logger('avar_all_node').fatal('no node could start')
        rclpy.try_shutdown()
        sys.exit(1)
    executor = MultiThreadedExecutor(num_threads=THREADS)
    for node in nodes:
        executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
