"""Jumps whose stroke an outside controller drives, in the core (no ROS): the reference
controller's law against the sim's own jump, determinism, lockstep across threads, clipping,
a silent controller, refused commands and settings, and the verdict of such a run."""

import dataclasses
import threading
import time

import pytest

from jump_design_pkg import model
from jump_sim_pkg.core import export
from jump_sim_pkg.core.control import CommandSlot, ControllerRefused, ControllerSilent
from jump_sim_pkg.core.jump import Control, Landing, SimConfig, Status, run_jump
from jump_design_pkg.catalog import catalog
from jump_design_pkg.drive import drive_of
from jump_design_pkg.motor import family_motor
from jump_sim_pkg.core.report import sim_report
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.core.verdict import OUTSIDE_CONTROL, Tolerances, judge
from jump_sim_pkg.ros import reference_controller as ref

EXTERNAL = SimConfig(control=Control.EXTERNAL, sample_period=0.0)


def robot_of(l, j_hat, m_hat) -> RobotSpec:
    return RobotSpec.of_design(model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0])


def reflex_of(robot: RobotSpec) -> ref.JumpReflex:
    """The reference controller's law, knowing what the robot's URDF tells it."""
    return ref.JumpReflex(ref.Robot(export.urdf(robot)), 1e-3)


def in_process(reflex: ref.JumpReflex, slot: CommandSlot, log=None):
    """on_control answering each state at once through the slot (what lockstep waits for)."""
    def on_control(sample):
        force = reflex.command(sample.stroke, sample.stroke_velocity,
                               sample.ground_force)
        if log is not None:
            log.append((sample.time, sample.stroke, sample.stroke_velocity, force))
        slot.offer([force])
    return on_control


def controlled_run(robot, config=EXTERNAL, reflex=None, log=None):
    slot = CommandSlot()
    reflex = reflex or reflex_of(robot)
    return run_jump(robot, config, commands=slot, on_control=in_process(reflex, slot, log))


@pytest.mark.parametrize("l, j_hat, m_hat", [(0.1, 0.05, 20.0), (0.4, 1.0, 10.0),
                                             (2.0, 0.05, 20.0)])
@pytest.mark.parametrize("landing", [Landing.BRAKE, Landing.NONE])
def test_the_reference_law_jumps_as_the_sims_own_control_within_a_tenth_of_a_percent(
        l, j_hat, m_hat, landing):
    robot = robot_of(l, j_hat, m_hat)
    canned = run_jump(robot, SimConfig(landing=landing, sample_period=0.0))
    out = controlled_run(robot, dataclasses.replace(EXTERNAL, landing=landing))
    assert out.status == Status.OK, out.message
    assert out.message.startswith("outside control: ")
    assert out.h_max == pytest.approx(canned.h_max, rel=1e-3)
    assert out.v_stroke_end == pytest.approx(canned.v_stroke_end, rel=1e-3)
    assert out.stroke_time == pytest.approx(canned.stroke_time, rel=1e-3)
    # a command at the start of every period of the run's controlled part (1 kHz)
    controlled_time = out.sim_time - out.t_stroke_start
    assert abs(out.commands - controlled_time * 1000.0) <= 2
    assert out.commands_clipped == 0
    if landing == Landing.BRAKE:  # it braked and came to rest under the controller
        assert out.t_settled > out.t_touchdown > out.t_apex
        assert out.peak_leg_load_landing == pytest.approx(canned.peak_leg_load_landing, rel=0.02)


@pytest.mark.parametrize("limited", [False, True])
def test_a_motors_stroke_under_the_reference_law_is_its_full_voltage_push(limited):
    design = model.solve_design(0.4, jump_rate=0.92, mass_rate=1.9)[0]
    reference = catalog()["maxon_ec_max_22_283856"].motor
    if limited:  # its driver's current limit at half its stall current
        reference = dataclasses.replace(reference, peak_current=6.0)
    motor = family_motor(reference, 2.0 * float(design.specific_power), float(design.m_act))
    motor = dataclasses.replace(motor.scalar(), name="family")
    robot = RobotSpec.of_design(design).driven_by(motor, drive_of(design, motor, 0.0).ratio)
    canned = run_jump(robot, SimConfig(landing=Landing.NONE, sample_period=0.0))
    out = controlled_run(robot, dataclasses.replace(EXTERNAL, landing=Landing.NONE))
    assert out.status == Status.OK, out.message
    assert out.h_max == pytest.approx(canned.h_max, rel=1e-3)
    assert out.stroke_time == pytest.approx(canned.stroke_time, rel=1e-3)
    # it asks for F, more than the motor gives at speed: applied at full voltage, and said
    assert out.commands_clipped > 0


def test_two_runs_of_one_controller_are_identical():
    robot = robot_of(0.4, 1.0, 10.0)
    logs, outcomes = [], []
    for _ in range(2):
        log = []
        outcomes.append(controlled_run(robot, log=log))
        logs.append(log)
    assert logs[0] == logs[1] and len(logs[0]) > 100
    first, second = (dataclasses.asdict(o) for o in outcomes)
    first.pop("wall_time"), second.pop("wall_time")
    assert first == second


def test_lockstep_with_a_controller_on_another_thread_is_the_in_process_run():
    """The controller hears each state on a queue and answers late; lockstep waits for it."""
    robot = robot_of(0.4, 1.0, 10.0)
    reference = controlled_run(robot)
    slot, states, reflex = CommandSlot(), [], reflex_of(robot)
    heard = threading.Condition()

    def controller():
        answered = 0
        while True:
            with heard:
                heard.wait_for(lambda: len(states) > answered)
                sample = states[answered]
            if sample is None:
                return
            time.sleep(1e-4 if answered % 50 else 2e-3)  # now and then slower than a step
            slot.offer([reflex.command(sample.stroke, sample.stroke_velocity,
                                       sample.ground_force)])
            answered += 1

    def on_control(sample):
        with heard:
            states.append(sample)
            heard.notify()

    thread = threading.Thread(target=controller)
    thread.start()
    try:
        out = run_jump(robot, EXTERNAL, commands=slot, on_control=on_control)
    finally:
        on_control(None)
        thread.join(timeout=60)
    assert out.status == Status.OK, out.message
    assert (out.h_max, out.steps, out.commands) == (reference.h_max, reference.steps,
                                                    reference.commands)


def test_commands_beyond_the_actuator_are_applied_at_its_limit_and_counted():
    robot = robot_of(0.4, 1.0, 10.0)
    canned = run_jump(robot, SimConfig(landing=Landing.NONE, sample_period=0.0))
    reflex = reflex_of(robot)
    reflex.robot.force *= 10.0  # it asks ten times what the actuator has
    out = controlled_run(robot, dataclasses.replace(EXTERNAL, landing=Landing.NONE), reflex)
    assert out.status == Status.OK, out.message
    assert out.peak_actuator_force == pytest.approx(robot.force, rel=1e-9)
    assert out.h_max == pytest.approx(canned.h_max, rel=1e-3)
    assert 0 < out.commands_clipped <= out.commands


def test_a_silent_controller_ends_the_run_with_an_outcome_that_says_so():
    robot = robot_of(0.4, 1.0, 10.0)
    for lockstep, says in ((True, "no command answered the state at"),
                           (False, "more than command_timeout 0.2 s")):
        config = dataclasses.replace(EXTERNAL, lockstep=lockstep, command_timeout=0.2)
        start = time.monotonic()
        out = run_jump(robot, config, commands=CommandSlot(), on_control=lambda _: None)
        assert out.status == Status.TIMEOUT, out.message
        assert "outside control ended the run during stroke" in out.message
        assert says in out.message
        assert time.monotonic() - start < 30.0  # ended, not hung


def test_a_controller_that_stops_answering_mid_flight_is_named_at_that_time():
    robot = robot_of(0.4, 1.0, 10.0)
    slot, reflex = CommandSlot(), reflex_of(robot)
    answer = in_process(reflex, slot)

    def on_control(sample):
        if reflex.phase != "flight":
            answer(sample)

    config = dataclasses.replace(EXTERNAL, command_timeout=0.2)
    out = run_jump(robot, config, commands=slot, on_control=on_control)
    assert out.status == Status.TIMEOUT
    assert "during flight" in out.message and out.t_liftoff > 0.0


def test_a_cancel_while_waiting_for_a_command_cancels():
    robot = robot_of(0.4, 1.0, 10.0)
    asked = time.monotonic()
    out = run_jump(robot, dataclasses.replace(EXTERNAL, command_timeout=600.0),
                   should_stop=lambda: time.monotonic() > asked + 0.3,
                   commands=CommandSlot(), on_control=lambda _: None)
    assert out.status == Status.CANCELLED, out.message


def test_the_slot_takes_one_finite_number_and_refuses_the_rest_with_the_reason():
    slot = CommandSlot()
    assert slot.offer([float("nan")]) == "the stroke force nan is not a finite number"
    assert "is not a finite number" in slot.offer([float("inf")])
    assert slot.offer([1.0, 2.0]).startswith("2 values where one is expected")
    assert slot.offer([]).startswith("0 values")
    assert (slot.refused, slot.count(), slot.newest()[0]) == (4, 0, None)
    assert slot.offer([3.5]) == ""
    assert (slot.count(), slot.newest()[0]) == (1, 3.5)
    assert slot.after(0, timeout=0.01) == 3.5  # one more than 0 came: no wait
    slot.forget()  # a run starts: what came before answers none of its states
    assert slot.newest()[0] is None
    with pytest.raises(ControllerSilent):
        slot.after(0, timeout=0.05)
    slot.offer([4.0])
    assert slot.after(0, timeout=0.01) == 4.0


def test_a_run_that_cannot_be_controlled_is_refused_naming_the_setting():
    robot = robot_of(0.4, 1.0, 10.0)
    for config, field in ((dataclasses.replace(EXTERNAL, landing=Landing.LOCKED), "landing"),
                          (dataclasses.replace(EXTERNAL, control_rate=0.0), "control_rate"),
                          (dataclasses.replace(EXTERNAL, command_timeout=-1.0),
                           "command_timeout"),
                          (dataclasses.replace(EXTERNAL, lockstep="yes"), "lockstep")):
        out = run_jump(robot, config, commands=CommandSlot(), on_control=lambda _: None)
        assert out.status == Status.REJECTED and out.message.startswith(f"{field}: "), (
            out.message)
    out = run_jump(robot, EXTERNAL)  # no commands to take
    assert out.status == Status.REJECTED and out.message.startswith("control: ")
    # a period shorter than a step would be a command a step
    out = run_jump(robot, dataclasses.replace(EXTERNAL, control_rate=1e6),
                   commands=CommandSlot(), on_control=lambda _: None)
    assert out.status == Status.REJECTED and "control_rate: 1e+06 Hz is faster" in out.message

    def refuse(_sample):
        raise ControllerRefused("controller: 'x' refused the run's robot_description: no")
    out = run_jump(robot, EXTERNAL, commands=CommandSlot(), on_control=refuse)
    assert out.status == Status.REJECTED and out.message.startswith("controller: 'x' refused")


def test_an_outside_controllers_jump_is_judged_on_its_loads_and_says_so():
    design, objective = model.solve_design(0.4, jump_rate=1.0, mass_rate=10.0)
    robot = RobotSpec.of_design(design)
    out = controlled_run(robot)
    report = model.design_report(design, objective, "outside")
    result = sim_report(out, report["l_acc"], report["P_buc"])
    assert result["settings"]["control"] == "external"
    assert result["settings"]["lockstep"] is True
    verdict = judge(report, result, Tolerances())
    assert OUTSIDE_CONTROL in verdict["reason"]
    assert verdict["predicted_h_max"] == 0.0 and verdict["measured_h_max"] == 0.0
    assert verdict["peak_leg_load_landing"] == out.peak_leg_load_landing > 0.0
    # the paper's sizing: its leg buckles at landing, and an outside jump is judged so too
    assert not verdict["leg_load_ok"] and verdict["reason"].startswith("LEG FAILS at landing")
