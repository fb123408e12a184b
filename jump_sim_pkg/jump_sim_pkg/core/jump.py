"""One simulated jump of a two-mass robot in MuJoCo: run, observe, measure. No ROS.

run_jump takes a JumpSimulation (simulation.py: the model, its named readouts and controls)
through the phases of a jump, which a Stepper (stepper.py) advances: the sim's own (phases.py:
crouch, stroke and catch, flight to the apex; landing.py: descent, touchdown, brake, settle),
or, where an outside controller drives the stroke, controlled.py's, which only observe and
measure. It measures the outcome.

Every figure in a `JumpOutcome` is measured from MuJoCo's state (qpos, qvel, constraint and
actuator forces, the model's masses), never taken from the design equations. The design's
figures enter only the timestep policy and the time limits.
"""

from __future__ import annotations

import math
import time
from typing import Callable, Optional

from jump_sim_pkg.core.control import CommandSlot
from jump_sim_pkg.core.controlled import ControlledJump
from jump_sim_pkg.core.outcome import (Control, JumpOutcome, Landing, Phase, Sample,  # noqa: F401
                                       SimConfig, Status)
from jump_sim_pkg.core.phases import CROUCH_CONTACT_TIMES, Jump
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.core.simulation import JumpSimulation
from jump_sim_pkg.core.landing import SETTLED_CONTACT_TIMES
from jump_sim_pkg.core.stepper import MAX_STEPS

# Highest rise a simulated robot may be able to reach, in leg lengths: J^ of about 1000 (the
# paper's example is 0.92). Higher, the landing alone outruns MAX_STEPS (J^ = 1e6 at 0.1 m
# took 13 s to reach it); such a design is refused at once.
MAX_RISE = 1000.0  # [l]


def run_jump(robot: RobotSpec, config: SimConfig = SimConfig(),
             on_sample: Optional[Callable[[Sample], None]] = None,
             on_phase: Optional[Callable[[Sample], None]] = None,
             should_stop: Optional[Callable[[], bool]] = None,
             on_start: Optional[Callable[["JumpSimulation"], None]] = None,
             commands: Optional[CommandSlot] = None,
             on_control: Optional[Callable[[Sample], None]] = None) -> JumpOutcome:
    """Simulate one whole jump and measure it.

    on_sample gets the state every config.sample_period of sim time, on_phase at every phase
    change; should_stop is polled about every millisecond of wall time and cancels the run;
    on_start gets the simulation before the first step (to render from its model and data).
    Under outside control (config.control EXTERNAL) on_control gets the state at the start of
    each control period, and the period's stroke force comes from `commands`
    (controlled.ControlledJump). Faults come back as an outcome with a status, never as an
    exception.
    """
    wall_start = time.perf_counter()
    try:
        sim = JumpSimulation(robot, config)
    except ValueError as error:
        return JumpOutcome(status=Status.REJECTED, message=str(error))
    outcome = JumpOutcome(status=Status.OK, message="", timestep=sim.dt * sim.scale.time,
                          flight_timestep=sim.flight_dt * sim.scale.time,
                          contact_stiffness=sim.contact_stiffness,
                          stop_stiffness=sim.stop_stiffness, damping_ratio=config.damping_ratio,
                          force_scale=config.force_scale, landing=config.landing,
                          control=config.control)
    external = config.control == Control.EXTERNAL
    if external and commands is None:
        return JumpOutcome(status=Status.REJECTED, message=(
            "control: external needs an outside controller's commands, and none was given "
            "(a sim node's run takes them on its commands topic)"))
    if on_start is not None:
        on_start(sim)
    try:
        t_end = _sim_time_limit(sim, outcome)
        if external:
            outcome.control_rate, outcome.lockstep = config.control_rate, config.lockstep
            outcome.command_timeout = config.command_timeout
            jump = ControlledJump(sim, outcome, t_end, on_sample, on_phase, should_stop,
                                  commands, on_control)
        else:
            jump = Jump(sim, outcome, t_end, on_sample, on_phase, should_stop)
    except ValueError as error:
        outcome.status, outcome.message = Status.REJECTED, str(error)
        return outcome
    jump.run_to_end()
    outcome.wall_time = time.perf_counter() - wall_start
    return outcome


def _sim_time_limit(sim: JumpSimulation, outcome: JumpOutcome) -> float:
    """The run's limit of sim time [scaled], which the outcome reports in s; ValueError for a
    robot the simulation refuses up front (one that could rise too high, or whose shortest
    run would outrun MAX_STEPS)."""
    s, ts = sim.scale, sim.time_scales
    crouch_time = CROUCH_CONTACT_TIMES * ts.contact
    # the height all the stroke's work could reach: an upper bound of h_max [l]; a motor's
    # body never outruns its no-load speed, which bounds it too
    h_bound = sim.force * sim.l_acc / (sim.m_body + sim.m_leg)
    if sim.scaled.speed_slope > 0.0:
        v_no_load = sim.scaled.stall_force / sim.scaled.speed_slope
        h_bound = min(h_bound, 0.5 * (sim.m_body * v_no_load / (sim.m_body + sim.m_leg)) ** 2)
    h_bound = max(1.0, h_bound)
    if h_bound > MAX_RISE:
        raise ValueError(
            f"design: its stroke's work could lift it {h_bound * s.length:.3g} m, "
            f"{h_bound:.3g} leg lengths; the simulation takes robots up to {MAX_RISE:g} "
            f"(its step budget holds their flight and landing)")
    if sim.config.max_sim_time > 0.0:
        t_end = sim.config.max_sim_time / s.time
    else:  # generous: the stroke, the highest flight, settling
        t_end = crouch_time + 20.0 * ts.stroke + 4.0 * math.sqrt(2.0 * h_bound) + 10.0
    outcome.max_sim_time = t_end * s.time
    # Refuse up front what could not finish within MAX_STEPS even on its shortest path.
    shortest = ((crouch_time + ts.stroke + SETTLED_CONTACT_TIMES * ts.contact) / sim.dt
                + 2.0 * math.sqrt(2.0 * h_bound) / sim.flight_dt
                if sim.config.max_sim_time <= 0.0 else 0.0)
    if shortest > MAX_STEPS:
        raise ValueError(f"timestep: a jump that may rise {h_bound * s.length:.3g} m in steps "
                         f"of {sim.dt * s.time:.3g} s would take more than {MAX_STEPS} steps")
    return t_end
