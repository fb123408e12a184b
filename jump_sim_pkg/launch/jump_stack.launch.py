"""The jump stack on a full ROS 2 Jazzy install: design, sim, monitor and sweep nodes, and
robot_state_publisher where it is installed.

ros2 launch jump_sim_pkg jump_stack.launch.py [auto:=true] [params_file:=FILE.yaml]
    [use_sim_time:=true] [namespace:=NS] [robot_state_publisher:=auto|true|false]

params_file: ROS 2 parameters YAML for the nodes (the template, config/stack_params.yaml, is
the default); `./jumpctl up --params-file FILE.yaml` takes the same file. use_sim_time, the
launch argument, wins over the file's. namespace: the nodes' namespace, where the stack's
relative names resolve (NS/jump/simulate, ...), as `./jumpctl up --namespace NS`.
robot_state_publisher (auto: where the package is installed): started beside the stack, it
owns robot_description (the sim node sets each run's URDF as its parameter) and publishes the
robot's TF from joint_states, so RViz's RobotModel display shows the jump; without it the sim
node publishes robot_description itself, and the markers on jump/markers need no TF.
"""

import os

from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, SetEnvironmentVariable
from launch.substitutions import EnvironmentVariable, LaunchConfiguration
from launch_ros.actions import Node


def _robot_state_publisher(context) -> bool:
    """Whether to start robot_state_publisher: as asked, or (auto) where it is installed."""
    wanted = LaunchConfiguration("robot_state_publisher").perform(context)
    try:
        get_package_share_directory("robot_state_publisher")
        installed = True
    except PackageNotFoundError:
        installed = False
    if wanted == "true" and not installed:
        raise RuntimeError("robot_state_publisher:=true, but it is not installed "
                           "(sudo apt install ros-jazzy-robot-state-publisher)")
    return wanted == "true" or (wanted == "auto" and installed)


def _nodes(context) -> list:
    auto = LaunchConfiguration("auto")
    params_file = LaunchConfiguration("params_file")
    use_sim_time = LaunchConfiguration("use_sim_time")
    namespace = LaunchConfiguration("namespace")
    nodes = []
    describer = ""
    if _robot_state_publisher(context):
        from jump_sim_pkg.core.export import example_urdf
        describer = "robot_state_publisher"
        nodes.append(Node(package="robot_state_publisher", executable="robot_state_publisher",
                          name="robot_state_publisher", namespace=namespace, output="screen",
                          parameters=[{"robot_description": example_urdf(),
                                       "use_sim_time": use_sim_time}]))
    return nodes + [
        Node(package="jump_design_pkg", executable="design_node", name="design_node",
             namespace=namespace, output="screen",
             parameters=[params_file, {"use_sim_time": use_sim_time}]),
        Node(package="jump_sim_pkg", executable="sim_node", name="sim_node",
             namespace=namespace, output="screen",
             parameters=[params_file, {"auto_simulate": auto, "use_sim_time": use_sim_time,
                                       "robot_state_publisher": describer}]),
        Node(package="jump_sim_pkg", executable="monitor_node", name="monitor_node",
             namespace=namespace, output="screen",
             parameters=[params_file, {"expect_every_design": auto,
                                       "use_sim_time": use_sim_time}]),
        Node(package="jump_sim_pkg", executable="sweep_node", name="sweep_node",
             namespace=namespace, output="screen",
             parameters=[params_file, {"use_sim_time": use_sim_time}]),
    ]


def generate_launch_description() -> LaunchDescription:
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
        DeclareLaunchArgument("robot_state_publisher", default_value="auto",
                              choices=["auto", "true", "false"],
                              description="start robot_state_publisher (auto: where it is "
                                          "installed) for RViz's RobotModel and TF"),
        OpaqueFunction(function=_nodes),
    ])
