"""Launch the avar_ros pipeline as separate processes (needs a ROS 2 install with `ros2 launch`).

    ros2 launch avar_ros avar.launch.py [sim:=true]

`sim:=true` adds sensor_sim_node replaying the bundled synthetic demo session.
"""

from avar_ros.nodes import PIPELINE, SIMULATOR


def generate_launch_description():
    """Return the launch description: the pipeline nodes, and the simulator when sim:=true."""
    import os

    from ament_index_python.packages import get_package_share_directory
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument
    from launch.conditions import IfCondition
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    config = os.path.join(get_package_share_directory('avar_ros'), 'config')
    nodes = [Node(package='avar_ros', executable=exe, parameters=[os.path.join(config, yaml)],
                  output='screen') for exe, yaml in PIPELINE]
    exe, yaml = SIMULATOR
    nodes.append(Node(package='avar_ros', executable=exe, parameters=[os.path.join(config, yaml)],
                      output='screen', condition=IfCondition(LaunchConfiguration('sim'))))
    return LaunchDescription(
        [DeclareLaunchArgument('sim', default_value='false',
                               description='replay the bundled synthetic demo session')] + nodes)
