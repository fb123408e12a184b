"""The ROS 2 launch file (for full installs), checked without `launch`, which is not on PyPI:
it starts each node by an executable its package installs, and sets only parameters that
node declares. It does not prove that `ros2 launch` runs it."""

import ast
import pathlib
from importlib.metadata import entry_points

import domain_coordinator
import rclpy

from jump_design_pkg.design_node import DesignNode
from jump_sim_pkg.monitor_node import MonitorNode
from jump_sim_pkg.sim_node import SimNode
from jump_sim_pkg.sweep_node import SweepNode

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
            tables = getattr(args.get("parameters"), "elts", [])  # a list of dicts
            params = [ast.literal_eval(key) for table in tables for key in table.keys]
            nodes.append({key: ast.literal_eval(args[key])
                          for key in ("package", "executable", "name")} | {"params": params})
    return nodes


def test_the_launch_file_starts_the_stack_s_nodes_by_installed_executables():
    nodes = launched_nodes()
    assert sorted(node["name"] for node in nodes) == sorted(NODE_CLASSES)
    installed = {(ep.dist.name.replace("-", "_"), ep.name): ep.value
                 for ep in entry_points(group="console_scripts") if ep.dist is not None}
    for node in nodes:
        target = installed.get((node["package"], node["executable"]))
        assert target is not None, node
        # the executable runs the module of the node class of that name
        assert target.split(":")[0] == NODE_CLASSES[node["name"]].__module__, (node, target)


def test_every_parameter_the_launch_file_sets_is_declared_by_its_node():
    nodes = [node for node in launched_nodes() if node["params"]]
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
