"""avar_all_node: the pipeline nodes (refiner, vision, audio, fusion, markers) in one process.

For robots that want fewer processes: the five nodes talk over the same topics as the separate
executables. Parameters per node as usual:
`--ros-args --params-file pose_refiner.yaml --params-file vision_classifier.yaml ...`.
Each node spins its own SingleThreadedExecutor in its own thread, so a long spaCy parse or a
vision inference runs beside the refiner instead of blocking it, and each executor waits only on
its own node's entities (one executor over all five nodes fell behind: docs/robustness.md). A node
that cannot start (the fastText model missing, say) is replaced by a stand-in that reports why on
/diagnostics at ERROR; the others run on.
torch is kept out of the process (spaCy would otherwise load it), so the vision node runs its
numpy backend here.
"""
import sys
import threading

import rclpy
from rclpy.executors import SingleThreadedExecutor

from avar_ros.ros.diagnostics import ERROR, NodeDiagnostics
from avar_ros.ros.guard import GuardedNode
from avar_ros.ros.spin import ending_quietly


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
    executors = []
    for node in nodes:
        executors.append(SingleThreadedExecutor())
        executors[-1].add_node(node)
    threads = [threading.Thread(target=spin, args=(executor,), name=node.get_name(), daemon=True)
               for executor, node in zip(executors[1:], nodes[1:])]
    for thread in threads:
        thread.start()
    try:
        spin(executors[0])
    finally:
        rclpy.try_shutdown()
        for thread in threads:
            thread.join(5.0)
        for executor, node in zip(executors, nodes):
            executor.shutdown()
            node.destroy_node()


def spin(executor) -> None:
    """Spin `executor` until Ctrl-C or the context shuts down."""
    with ending_quietly():
        executor.spin()


if __name__ == '__main__':
    main()
