"""The code's plan, checked by reading it: the packages' import graph (no circles; a physics
core with no ROS in it; nodes that never import each other; a daemon that serves the calls,
not the command line) and the size of every unit. Nothing here runs the code."""

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGES = {"jump_stack_pkg": ROOT / "jump_stack_pkg" / "jump_stack_pkg",
            "jump_design_pkg": ROOT / "jump_design_pkg" / "jump_design_pkg",
            "jump_sim_pkg": ROOT / "jump_sim_pkg" / "jump_sim_pkg"}
# Top-level packages that are ROS: the client library and every message package.
ROS = ("rclpy", "rosidl", "rcl", "launch", "launch_ros", "ament_index_python", "rosbags",
       "mcap_ros2", "jump_msgs_defs", "jump_stack_pkg")
# [lines] the longest function or method, class and module of the packages' code
MOST_FUNCTION, MOST_CLASS, MOST_MODULE = 60, 300, 500


def _modules() -> dict[str, pathlib.Path]:
    found = {}
    for package, folder in PACKAGES.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder.parent).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            found[name] = path
    return found


MODULES = _modules()


def _imports(path: pathlib.Path) -> set[str]:
    """Every module the file imports, anywhere in it (a function's late import is an edge
    too): project modules by their full name, others by their top-level package."""
    named = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            named.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            named.add(node.module)
            named.update(f"{node.module}.{alias.name}" for alias in node.names)
    found = set()
    for name in named:
        if name in MODULES:
            found.add(name)
        elif name.split(".")[0] not in PACKAGES:
            found.add(name.split(".")[0])
    return found


GRAPH = {name: _imports(path) - {name} for name, path in MODULES.items()}


def _is_ros(name: str) -> bool:
    return name.startswith(ROS) or name.endswith(("_msgs", "_interfaces"))


def _reach(name: str) -> set[str]:
    """Every module `name` imports, directly or through the project's modules."""
    seen, todo = set(), [name]
    while todo:
        for other in GRAPH.get(todo.pop(), ()):
            if other not in seen:
                seen.add(other)
                todo.append(other)
    return seen


def test_the_packages_have_the_wings_the_readme_names():
    for wing in ("core", "ros", "cli"):
        assert f"jump_sim_pkg.{wing}" in MODULES, wing
    assert len([m for m in MODULES if m.startswith("jump_sim_pkg.core.")]) >= 8


@pytest.mark.parametrize("module", sorted(m for m in MODULES
                                          if m.startswith("jump_sim_pkg.core")))
def test_the_core_reaches_no_ros(module):
    assert not sorted(m for m in _reach(module) if _is_ros(m))


def test_the_design_library_reaches_no_ros_but_through_its_node_and_messages():
    for module in ("jump_design_pkg.model", "jump_design_pkg.quantities",
                   "jump_design_pkg.plots"):
        assert not sorted(m for m in _reach(module) if _is_ros(m)), module
    rclpy_users = sorted(m for m in MODULES if m.startswith("jump_design_pkg")
                         and "rclpy" in _reach(m))
    assert rclpy_users == ["jump_design_pkg.design_node"]


def test_no_import_circles():
    # a module reached from itself is on a circle
    circles = sorted(m for m in MODULES if m in _reach(m) and not m.endswith("__init__"))
    assert not circles


def test_nodes_never_import_each_other():
    nodes = {m for m in MODULES if m.endswith("_node")}
    assert len(nodes) == 4
    for node in nodes:
        assert not (GRAPH[node] & nodes), node


def test_the_daemon_serves_the_calls_not_the_command_line():
    assert "jump_sim_pkg.cli.main" not in _reach("jump_sim_pkg.cli.daemon")
    assert "jump_sim_pkg.cli.calls" in GRAPH["jump_sim_pkg.cli.daemon"]


def _units(path: pathlib.Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            yield node, node.end_lineno - node.lineno + 1


@pytest.mark.parametrize("module", sorted(MODULES))
def test_every_unit_is_short(module):
    path = MODULES[module]
    assert path.read_text().count("\n") <= MOST_MODULE
    long = [(node.name, size) for node, size in _units(path)
            if size > (MOST_CLASS if isinstance(node, ast.ClassDef) else MOST_FUNCTION)]
    assert not long
