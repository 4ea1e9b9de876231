"""Launch the avar_ros pipeline as separate processes (needs a ROS 2 install with `ros2 launch`).

    ros2 launch avar_ros avar.launch.py [sim:=true] [namespace:=left] [use_sim_time:=true]

`sim:=true` adds sensor_sim_node replaying the bundled synthetic demo session; `namespace` moves
the whole pipeline (every topic but /diagnostics and /clock); `use_sim_time:=true` runs the nodes
on /clock, which sensor_sim then publishes. The pipeline nodes respawn when they die.
"""

from avar_ros.nodes import PIPELINE, SIMULATOR

RESPAWN_DELAY = 2.0  # s before a node that died is started again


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
    namespace = LaunchConfiguration('namespace')
    sim_time = {'use_sim_time': LaunchConfiguration('use_sim_time')}
    nodes = [Node(package='avar_ros', executable=exe, namespace=namespace, output='screen',
                  parameters=[os.path.join(config, yaml), sim_time], respawn=True,
                  respawn_delay=RESPAWN_DELAY) for exe, yaml in PIPELINE]
    exe, yaml = SIMULATOR
    nodes.append(Node(package='avar_ros', executable=exe, namespace=namespace, output='screen',
                      parameters=[os.path.join(config, yaml), sim_time,
                                  {'publish_clock': LaunchConfiguration('use_sim_time')}],
                      condition=IfCondition(LaunchConfiguration('sim'))))
    return LaunchDescription([
        DeclareLaunchArgument('sim', default_value='false',
                              description='replay the bundled synthetic demo session'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the whole pipeline (e.g. left)'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='run on /clock (sensor_sim publishes it)'),
    ] + nodes)
