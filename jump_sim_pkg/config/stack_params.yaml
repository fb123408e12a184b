# Parameters of the jump stack's nodes, in the ROS 2 parameters format: the launch file's
# default params_file, and a template for your own (`ros2 launch jump_sim_pkg
# jump_stack.launch.py params_file:=my.yaml`, or `./jumpctl up --params-file my.yaml`).
# Where a parameter is in two sections (`/**` and a node's), the later one wins. Doubles are
# written with a decimal point (100.0): rclpy refuses an integer for one. `use_sim_time` comes
# from the launch argument, over this file. `ros2 param list` on a running stack shows every name.
/**:
  ros__parameters:
    use_sim_time: false
# design_node:
#   ros__parameters:
#     e: 6.9e10          # real aluminium [N/m^2]
#     k_foot: 1.0e5      # a pad under the foot [N/m]
# sim_node:
#   ros__parameters:
#     landing_mode: brake
#     joint_state_rate: 100.0
# monitor_node:
#   ros__parameters:
#     landing_load_tolerance: 0.03
