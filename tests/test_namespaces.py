"""Two stacks side by side in one ROS domain, each in a namespace of its own: every name of the
stack is relative, so each stack's clients, monitor and recordings see that stack alone."""

import json

from jump_stack_pkg.qos import KEPT_RESULTS
from jump_msgs_defs.msg import JumpResult, SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_stack_pkg.client import StackClient

from conftest import run_jumpctl, wait_matched, wait_until

READY = 60.0  # [s] for six fresh node processes to be discovered, on a loaded machine


def test_two_stacks_in_two_namespaces_answer_each_its_own(start_stack):
    start_stack(namespace="/left")
    start_stack(namespace="right")  # a namespace without its leading slash is the same
    with StackClient("left_client", namespace="/left") as left, \
            StackClient("right_client", namespace="/right") as right:
        assert left.stack_ready(READY) and right.stack_ready(READY)
        heard = {"left": [], "right": [], "root": []}
        subscriptions = {
            name: client.node.create_subscription(
                JumpResult, topic, lambda msg, name=name: heard[name].append(msg), KEPT_RESULTS)
            for name, client, topic in (("left", left, "jump/result"),
                                        ("right", right, "jump/result"),
                                        ("root", left, "/jump/result"))}
        wait_matched(subscriptions["left"], subscriptions["right"])  # the root has no publisher
        design = left.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.1,
                                                   mass_rate=1.9))
        assert design.success, design.message
        answer = left.simulate(design.design, SimSettings())
        assert answer is not None and answer.success, left.last_failure
        verdict = left.verdict(design.design.design_id)
        assert verdict is not None and verdict.passed, verdict
        # jumpctl finds the right stack in its namespace, and starts none of its own
        run = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.2", "--mass-rate",
                          "1.9", "--namespace", "/right", "--json")
        assert run.returncode == 0, run.stderr
        right_id = json.loads(run.stdout)["design"]["design_id"]
        assert right.verdict(right_id) is not None
        assert wait_until(lambda: heard["left"] and heard["right"])
        assert [r.design_id for r in heard["left"]] == [design.design.design_id]
        assert [r.design_id for r in heard["right"]] == [right_id]
        assert heard["root"] == []  # nothing of either stack in the root namespace
        assert left.verdict(right_id, timeout_sec=0.5) is None
        assert right.verdict(design.design.design_id, timeout_sec=0.5) is None
        # the graph shows each node in its namespace, jumpctl having started none
        graph = left.node.get_node_names_and_namespaces()
        assert graph.count(("sim_node", "/right")) == 1, graph
        nodes = set(graph)
        assert {("sim_node", "/left"), ("sim_node", "/right"), ("monitor_node", "/left"),
                ("monitor_node", "/right")} <= nodes
    # a second stack in a namespace that has one is refused, naming what runs there
    up = run_jumpctl("up", "--namespace", "/left", timeout=60.0)
    assert up.returncode == 2, up.stderr
    assert "already running" in up.stderr and "namespace /left" in up.stderr, up.stderr


def test_a_namespace_that_is_no_ros_name_is_refused_before_anything_starts():
    for command in (("jump", "--jump-rate", "0.92", "--leg-length", "0.1"), ("up",)):
        run = run_jumpctl(*command, "--namespace", "1robot", timeout=60.0)
        assert run.returncode == 2, run.stderr
        assert "--namespace" in run.stderr and "number" in run.stderr, run.stderr
