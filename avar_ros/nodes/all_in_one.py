"""avar_all_node: pose_refiner, vision_classifier, audio_classifier and fusion in one process.

For robots that want fewer processes: the four nodes share one executor, and talk over the same
topics as the separate executables (intra-process where the middleware allows). Parameters per node
as usual: `--ros-args --params-file pose_refiner.yaml --params-file vision_classifier.yaml ...`.
"""
import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

from avar_ros.nodes.audio_node import AudioNode
from avar_ros.nodes.fusion_node import FusionNode
from avar_ros.nodes.pose_refiner_node import PoseRefinerNode
from avar_ros.nodes.vision_node import VisionNode


def main(args=None):
    """Build the four nodes, spin them on one executor until Ctrl-C or shutdown."""
    rclpy.init(args=args)
    nodes = [PoseRefinerNode(), VisionNode(), AudioNode(), FusionNode()]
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
