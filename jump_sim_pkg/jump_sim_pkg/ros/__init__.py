"""The ROS side of the simulation: the sim, monitor and sweep nodes, the conversions
between the core's values and the messages, markers, recording and the stack launcher."""
