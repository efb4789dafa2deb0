"""
A simulator and a controller in one namespace, with an optional recorder.

    ros2 launch fgnp_bringup sim_and_controller.launch.py genome:=best.json \
        [namespace:=w0] [mode:=lockstep] [use_sim_time:=true] [publish_clock:=false] \
        [record:=my_bag]

As turtlesim's multisim.launch.py: run it several times with other namespaces for pairs side
by side. /clock has one owner: the simulator publishes it when `publish_clock` is true, which
by default follows `use_sim_time`; of several pairs on sim time, give all but one
`publish_clock:=false`. The controller plays episode after episode (its start-up genome);
`record` names a new rosbag2/MCAP bag of the namespace's topics (empty: no bag). For full ROS 2
installs: `launch` is not on PyPI.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue


def generate_launch_description():
    """Declare the arguments; start the sim and the controller in the namespace."""
    namespace = LaunchConfiguration('namespace')
    use_sim_time = ParameterValue(LaunchConfiguration('use_sim_time'), value_type=bool)
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='fgnp',
                              description='namespace of the pair'),
        DeclareLaunchArgument('mode', default_value='lockstep',
                              description='simulator mode: lockstep or realtime'),
        DeclareLaunchArgument('genome', description='genome JSON file, e.g. best.json'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='the nodes follow /clock'),
        DeclareLaunchArgument('publish_clock', default_value=LaunchConfiguration('use_sim_time'),
                              description='the simulator publishes /clock (one owner of '
                              'several pairs)'),
        DeclareLaunchArgument('record', default_value='',
                              description='bag directory to record into; empty: none'),
        Node(package='fgnp_sim', executable='sim', namespace=namespace, output='screen',
             parameters=[{'mode': LaunchConfiguration('mode'),
                          'publish_clock': ParameterValue(LaunchConfiguration('publish_clock'),
                                                          value_type=bool),
                          'use_sim_time': use_sim_time}]),
        Node(package='fgnp_controller', executable='run', namespace=namespace,
             output='screen',
             parameters=[{'genome': LaunchConfiguration('genome'),
                          'record': LaunchConfiguration('record'),
                          'use_sim_time': use_sim_time}]),
    ])
