"""The jump stack on a full ROS 2 Jazzy install: design, sim, monitor and sweep nodes.

ros2 launch jump_sim_pkg jump_stack.launch.py [auto:=true]
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable
from launch.substitutions import EnvironmentVariable, LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    auto = LaunchConfiguration("auto")
    return LaunchDescription([
        # Discovery on this machine unless the caller's environment opens it (SUBNET, say).
        SetEnvironmentVariable("ROS_AUTOMATIC_DISCOVERY_RANGE", EnvironmentVariable(
            "ROS_AUTOMATIC_DISCOVERY_RANGE", default_value="LOCALHOST")),
        DeclareLaunchArgument("auto", default_value="false",
                              description="simulate every design the design node answers"),
        Node(package="jump_design_pkg", executable="design_node", name="design_node",
             output="screen"),
        Node(package="jump_sim_pkg", executable="sim_node", name="sim_node", output="screen",
             parameters=[{"auto_simulate": auto}]),
        Node(package="jump_sim_pkg", executable="monitor_node", name="monitor_node",
             output="screen", parameters=[{"expect_every_design": auto}]),
        Node(package="jump_sim_pkg", executable="sweep_node", name="sweep_node",
             output="screen"),
    ])
