<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>jump_sim_pkg</name>
  <version>0.1.0</version>
  <description>MuJoCo simulation of designed two-mass jumping robots, the jump monitor, the stack launcher and jumpctl.</description>
  <maintainer email="maintainers@users.noreply.twomassjumping.example">Twomassjumping maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>jump_msgs_defs</exec_depend>
  <exec_depend>jump_stack_pkg</exec_depend>
  <exec_depend>jump_design_pkg</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- MuJoCo has no Ubuntu package: rosdep installs it from PyPI (`pip install mujoco`). -->
  <exec_depend>python3-mujoco-pip</exec_depend>
  <!-- MuJoCo's offscreen renderer (jumpctl jump \-\-render, MUJOCO_GL=osmesa); the rosdep key
       installs libosmesa6-dev, which brings the libosmesa6 library. -->
  <exec_depend>libosmesa6-dev</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- Dask distributed (sweeps) has no rosdep key: requirements.txt pins it (pip install
       "dask[distributed]"). -->
  <exec_depend>action_msgs</exec_depend>
  <!-- The ROS simulation standard the sim node serves (ros-jazzy-simulation-interfaces); where
       the system has none, scripts/setup.sh builds the subset in standard/. -->
  <exec_depend>simulation_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>domain_coordinator</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
