"""The launcher's table of node parameters (wire.NODE_PARAMETERS) is what each node declares,
and `jumpctl up` checks what it is given against it before it starts anything."""

import domain_coordinator
import pytest
import rclpy
from rclpy.parameter import Parameter

from jump_design_pkg.design_node import DesignNode
from jump_stack_pkg.runtime import destroy_node
from jump_stack_pkg.wire import COMMON_PARAMETERS, NODE_PARAMETERS
from jump_sim_pkg.ros.monitor_node import MonitorNode
from jump_sim_pkg.ros.reference_controller import ReferenceController
from jump_sim_pkg.ros.sim_node import SimNode
from jump_sim_pkg.ros.stack import parse_params
from jump_sim_pkg.ros.sweep_node import SweepNode

from conftest import run_jumpctl

NODE_CLASSES = {"design_node": DesignNode, "sim_node": SimNode, "monitor_node": MonitorNode,
                "sweep_node": SweepNode, "reference_controller": ReferenceController}
TYPES = {Parameter.Type.DOUBLE: float, Parameter.Type.INTEGER: int,
         Parameter.Type.STRING: str, Parameter.Type.BOOL: bool}


def test_the_table_lists_every_parameter_each_node_declares_with_its_type():
    assert set(NODE_PARAMETERS) == set(NODE_CLASSES)
    with domain_coordinator.domain_id() as domain:  # a domain of their own (test_launch_file)
        rclpy.init(domain_id=domain)
        try:
            for name, node_class in NODE_CLASSES.items():
                node = node_class()
                try:
                    names = node.list_parameters([], 0).names
                    declared = {n: TYPES[node.get_parameter(n).type_] for n in names}
                finally:
                    if isinstance(node, SimNode):
                        node.shutdown()
                    destroy_node(node)
                assert declared == {**NODE_PARAMETERS[name], **COMMON_PARAMETERS}, name
        finally:
            rclpy.try_shutdown()


def test_values_take_the_declared_type():
    params = parse_params(["sim_node:real_time_factor=1", "sweep_node:workers=2",
                           "sim_node:auto_simulate=true", "sim_node:landing_mode=locked"])
    assert params == {"sim_node": {"real_time_factor": 1.0, "auto_simulate": True,
                                   "landing_mode": "locked"}, "sweep_node": {"workers": 2}}
    assert isinstance(params["sim_node"]["real_time_factor"], float)


@pytest.mark.parametrize("item, named", [
    ("sim_node:bogus_param=1", "bogus_param"),
    ("sim_node:landing_mode=foo", "landing_mode"),
    ("sim_node:force_scale=abc", "force_scale"),
    ("sim_node:force_scale=nan", "force_scale"),
    ("sweep_node:workers=1.5", "workers"),
    ("monitor_node:expect_every_design=yes", "expect_every_design"),
])
def test_jumpctl_up_refuses_a_bad_parameter_before_it_starts_anything(item, named):
    with pytest.raises(ValueError, match=named):
        parse_params([item])
    done = run_jumpctl("up", "--param", item, timeout=60.0)
    assert done.returncode == 2, done.stderr
    assert named in done.stderr and "Traceback" not in done.stderr
    assert "jump stack up" not in done.stdout


@pytest.mark.parametrize("item, named", [
    ("sim_node:force_scale=-1", "force_scale"),
    ("sim_node:robot_state_publisher=two words", "robot_state_publisher"),  # no node name
])
def test_jumpctl_up_exits_2_when_a_node_refuses_a_value(item, named):
    done = run_jumpctl("up", "--param", item, timeout=90.0)
    assert done.returncode == 2, (done.stdout, done.stderr)
    assert "sim_node did not start" in done.stderr and named in done.stderr, done.stderr
    assert "Traceback" not in done.stderr
    assert "jump stack up" not in done.stdout
