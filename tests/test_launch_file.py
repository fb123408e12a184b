"""The ROS 2 launch file (for full installs), checked without `launch`, which is not on PyPI:
it starts each node by an executable its package installs, and sets only parameters that
node declares. It does not prove that `ros2 launch` runs it."""

import ast
import pathlib
from importlib.metadata import entry_points

import domain_coordinator
import rclpy

from jump_design_pkg.design_node import DesignNode
from jump_sim_pkg.ros.monitor_node import MonitorNode
from jump_sim_pkg.ros.sim_node import SimNode
from jump_sim_pkg.ros.sweep_node import SweepNode

LAUNCH_FILE = (pathlib.Path(__file__).resolve().parents[1] / "jump_sim_pkg" / "launch"
               / "jump_stack.launch.py")
NODE_CLASSES = {"design_node": DesignNode, "sim_node": SimNode, "monitor_node": MonitorNode,
                "sweep_node": SweepNode}


def launched_nodes() -> list[dict]:
    """Each launch_ros Node(...) of the launch file: package, executable, name and the names
    of the parameters it sets."""
    nodes = []
    for call in ast.walk(ast.parse(LAUNCH_FILE.read_text())):
        if isinstance(call, ast.Call) and getattr(call.func, "id", None) == "Node":
            args = {kw.arg: kw.value for kw in call.keywords}
            # a list of dicts, and the params file (a launch argument)
            tables = [table for table in getattr(args.get("parameters"), "elts", [])
                      if isinstance(table, ast.Dict)]
            params = [ast.literal_eval(key) for table in tables for key in table.keys]
            nodes.append({key: ast.literal_eval(args[key])
                          for key in ("package", "executable", "name")} | {"params": params})
    return nodes


def test_the_launch_file_starts_the_stack_s_nodes_by_installed_executables():
    nodes = [node for node in launched_nodes() if node["package"] != "robot_state_publisher"]
    assert sorted(node["name"] for node in nodes) == sorted(NODE_CLASSES)
    installed = {(ep.dist.name.replace("-", "_"), ep.name): ep.value
                 for ep in entry_points(group="console_scripts") if ep.dist is not None}
    for node in nodes:
        target = installed.get((node["package"], node["executable"]))
        assert target is not None, node
        # the executable runs the module of the node class of that name
        assert target.split(":")[0] == NODE_CLASSES[node["name"]].__module__, (node, target)


def test_robot_state_publisher_is_started_with_a_robot_and_named_to_the_sim_node():
    # robot_state_publisher (not on PyPI) is built only on a full install: its parameters
    # are those its source (ros/robot_state_publisher, jazzy) declares, and use_sim_time
    rsp = [node for node in launched_nodes() if node["package"] == "robot_state_publisher"]
    assert [(node["executable"], node["name"]) for node in rsp] == [
        ("robot_state_publisher", "robot_state_publisher")]
    assert rsp[0]["params"] == ["robot_description", "use_sim_time"]
    text = LAUNCH_FILE.read_text()
    # the sim node hands each run's URDF to it by that name, and publishes none itself
    assert 'describer = "robot_state_publisher"' in text
    assert '"robot_state_publisher": describer' in text


def test_every_parameter_the_launch_file_sets_is_declared_by_its_node():
    nodes = [node for node in launched_nodes()
             if node["params"] and node["package"] != "robot_state_publisher"]
    assert nodes  # the file sets some (auto mode)
    # In a ROS domain of their own: built in the tests' domain (and destroyed), they broke
    # later stack tests of this process (goals unanswered, verdicts missing), 3 of them once.
    with domain_coordinator.domain_id() as domain:
        rclpy.init(domain_id=domain)
        _check_declared(nodes)


def _check_declared(nodes: list[dict]) -> None:
    try:
        for node in nodes:
            built = NODE_CLASSES[node["name"]]()  # the real node, in this process
            try:
                for name in node["params"]:
                    assert built.has_parameter(name), (node["name"], name)
            finally:
                if isinstance(built, SimNode):
                    built.shutdown()
                built.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_the_launch_file_s_params_file_is_read_as_jumpctl_up_reads_it(tmp_path):
    from jump_sim_pkg.ros.stack import load_params_file

    template = LAUNCH_FILE.parents[1] / "config" / "stack_params.yaml"
    assert "params_file" in LAUNCH_FILE.read_text() and template.exists()
    assert load_params_file(str(template)) == {name: {"use_sim_time": False}
                                               for name in NODE_CLASSES}
    mine = tmp_path / "mine.yaml"
    mine.write_text("/**:\n  ros__parameters:\n    e: 6.9e10\n"
                    "sim_node:\n  ros__parameters:\n    joint_state_rate: 100.0\n"
                    "    landing_mode: locked\n")
    assert load_params_file(str(mine)) == {"design_node": {"e": 6.9e10},
                                           "sim_node": {"joint_state_rate": 100.0,
                                                        "landing_mode": "locked"}}
    for text, named in [("simnode:\n  ros__parameters: {x: 1}\n", "unknown node 'simnode'"),
                        ("sim_node:\n  ros__parameters: {joint_rate: 1.0}\n", "joint_rate"),
                        ("sim_node:\n  ros__parameters: {landing_mode: soft}\n", "landing_mode"),
                        ("sim_node:\n  ros__parameters: {auto_simulate: 3}\n", "auto_simulate"),
                        ("sim_node: [1, 2]\n", "ros__parameters"), ("a: [\n", "mine.yaml"),
                        ("/**:\n  ros__parameters: {typo: 1.0}\n", "typo"),
                        # rclpy refuses an integer for a double: so does the check
                        ("sim_node:\n  ros__parameters: {joint_state_rate: 100}\n",
                         "write 100.0"),
                        ("sweep_node:\n  ros__parameters: {workers: '2'}\n", "workers")]:
        mine.write_text(text)
        try:
            load_params_file(str(mine))
        except ValueError as error:
            assert named in str(error), (text, error)
        else:
            raise AssertionError(f"accepted: {text!r}")


def test_jumpctl_up_refuses_a_bad_params_file_before_it_starts_anything(tmp_path):
    from conftest import run_jumpctl

    bad = tmp_path / "bad.yaml"
    bad.write_text("sim_node:\n  ros__parameters: {landing_mode: soft}\n")
    refused = run_jumpctl("up", "--params-file", str(bad), timeout=60.0)
    assert refused.returncode == 2 and "landing_mode" in refused.stderr, refused.stderr
    missing = run_jumpctl("up", "--params-file", str(tmp_path / "none.yaml"), timeout=60.0)
    assert missing.returncode == 2 and "none.yaml" in missing.stderr, missing.stderr
