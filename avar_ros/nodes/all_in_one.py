"""avar_all_node: the pipeline nodes (refiner, vision, audio, fusion, markers) in one process.

For robots that want fewer processes: the five nodes share one executor and talk over the same
topics as the separate executables. Parameters per node as usual:
`--ros-args --params-file pose_refiner.yaml --params-file vision_classifier.yaml ...`.
torch is kept out of the process (spaCy would otherwise load it), so the vision node runs its
numpy backend here.
"""
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor


def main(args=None):
    """Build the five nodes, spin them on one executor until Ctrl-C or shutdown."""
    sys.modules.setdefault('torch', None)
    from avar_ros.nodes.audio_node import AudioNode
    from avar_ros.nodes.fusion_node import FusionNode
    from avar_ros.nodes.markers_node import MarkersNode
    from avar_ros.nodes.pose_refiner_node import PoseRefinerNode
    from avar_ros.nodes.vision_node import VisionNode

    rclpy.init(args=args)
    try:
        nodes = [PoseRefinerNode(), VisionNode(), AudioNode(), FusionNode(), MarkersNode()]
    except (ValueError, FileNotFoundError, ImportError) as err:
        rclpy.logging.get_logger('avar_all_node').fatal(f'cannot start: {err}')
        rclpy.try_shutdown()
        sys.exit(1)
    executor = SingleThreadedExecutor()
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
