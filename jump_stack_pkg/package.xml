<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>jump_stack_pkg</name>
  <version>0.1.0</version>
  <description>What every node and client of the jump stack shares: the wire contract (every name beside its QoS), the nodes' main(), their diagnostics, and the typed clients of the stack.</description>
  <maintainer email="maintainers@users.noreply.twomassjumping.example">Twomassjumping maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>action_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>jump_msgs_defs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
