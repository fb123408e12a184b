"""The jump stack on a full ROS 2 Jazzy install: design, sim, monitor and sweep nodes.

ros2 launch jump_sim_pkg jump_stack.launch.py [auto:=true] [params_file:=FILE.yaml]
    [use_sim_time:=true] [namespace:=NS]

params_file: ROS 2 parameters YAML for the nodes (the template, config/stack_params.yaml, is
the default); `./jumpctl up --params-file FILE.yaml` takes the same file. use_sim_time, the
launch argument, wins over the file's. namespace: the nodes' namespace, where the stack's
relative names resolve (NS/jump/simulate, ...), as `./jumpctl up --namespace NS`.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable
from launch.substitutions import EnvironmentVariable, LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    auto = LaunchConfiguration("auto")
    params_file = LaunchConfiguration("params_file")
    use_sim_time = LaunchConfiguration("use_sim_time")
    namespace = LaunchConfiguration("namespace")
    template = os.path.join(get_package_share_directory("jump_sim_pkg"), "config",
                            "stack_params.yaml")
    return LaunchDescription([
        # Discovery on this machine unless the caller's environment opens it (SUBNET, say).
        SetEnvironmentVariable("ROS_AUTOMATIC_DISCOVERY_RANGE", EnvironmentVariable(
            "ROS_AUTOMATIC_DISCOVERY_RANGE", default_value="LOCALHOST")),
        DeclareLaunchArgument("auto", default_value="false",
                              description="simulate every design the design node answers"),
        DeclareLaunchArgument("params_file", default_value=template,
                              description="ROS 2 parameters YAML for the stack's nodes"),
        DeclareLaunchArgument("use_sim_time", default_value="false",
                              description="the nodes' clocks follow the sim node's /clock"),
        DeclareLaunchArgument("namespace", default_value="",
                              description="the nodes' namespace (default the root)"),
        Node(package="jump_design_pkg", executable="design_node", name="design_node",
             namespace=namespace, output="screen", parameters=[params_file, {"use_sim_time": use_sim_time}]),
        Node(package="jump_sim_pkg", executable="sim_node", name="sim_node",
             namespace=namespace, output="screen",
             parameters=[params_file, {"auto_simulate": auto, "use_sim_time": use_sim_time}]),
        Node(package="jump_sim_pkg", executable="monitor_node", name="monitor_node",
             namespace=namespace, output="screen", parameters=[params_file, {"expect_every_design": auto,
                                                        "use_sim_time": use_sim_time}]),
        Node(package="jump_sim_pkg", executable="sweep_node", name="sweep_node",
             namespace=namespace, output="screen", parameters=[params_file, {"use_sim_time": use_sim_time}]),
    ])
