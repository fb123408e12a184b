"""The MuJoCo jump against the design's prediction, in plain pytest (no ROS)."""

import dataclasses
import itertools
import math
import time

import mujoco
import pytest
from numpy.testing import assert_allclose

from jump_design_pkg import model
from jump_sim_pkg.core.jump import Landing, Phase, SimConfig, Status, run_jump
from jump_sim_pkg.core.simulation import JumpSimulation
from jump_sim_pkg.core.statics import stand
from jump_sim_pkg.core.robot import (CONSTRAINT_IMPEDANCE, CONTACT_MASS_RATIO, FOOT_IMPEDANCE,
                                GroundContact, RobotSpec)


robot_of = RobotSpec.of_design


def designed(l, j_hat=0.92, m_hat=1.9) -> model.Design:
    return model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0]


RANGE = list(itertools.product([0.01, 0.1, 2.0], [0.2, 1.9, 20.0], [0.05, 0.92, 3.0]))


@pytest.mark.parametrize("l, m_hat, j_hat", RANGE)
def test_h_max_within_five_hundredths_of_a_percent_over_the_range(l, m_hat, j_hat):
    design = designed(l, j_hat, m_hat)
    out = run_jump(robot_of(design), SimConfig(landing=Landing.NONE, sample_period=0.0))
    assert out.status == Status.OK, out.message
    assert abs(out.h_max / float(design.h_max) - 1.0) < 5e-4
    assert abs(out.e_los / float(design.e_los) - 1.0) < 5e-4
    assert abs(out.v_liftoff / float(design.v_jum) - 1.0) < 2.5e-4  # h_max goes with v^2
    assert out.t_stroke_start < out.t_catch <= out.t_liftoff < out.t_apex


def test_h_max_converges_as_the_timestep_shrinks():
    design = designed(1.0, 3.0, 0.2)  # the hard corner: light body, high jump
    heights = []
    for timestep in (1e-3, 2.5e-4, 6.25e-5, 1.5625e-5):
        out = run_jump(robot_of(design), SimConfig(timestep=timestep, landing=Landing.NONE,
                                                   sample_period=0.0))
        assert out.status == Status.OK, out.message
        heights.append(out.h_max)
    changes = [abs(b - a) for a, b in zip(heights, heights[1:])]
    assert all(a > b for a, b in zip(changes, changes[1:])), heights
    assert abs(heights[-1] / float(design.h_max) - 1.0) < 0.005


def test_weaker_actuator_jumps_as_the_equations_say_for_its_force():
    design = designed(0.1)
    out = run_jump(robot_of(design), SimConfig(force_scale=0.9, landing=Landing.NONE,
                                               sample_period=0.0))
    assert out.status == Status.OK
    expected = model.jump_rate_for_force(0.9 * design.F, design.m_hat, design.M,
                                         design.constants.g) * design.l_acc
    assert abs(out.h_max / float(expected) - 1.0) < 0.005
    assert out.h_max < 0.95 * float(design.h_max)  # and clearly below the design's


def test_leg_load_during_the_stroke_is_force_plus_leg_weight():
    design = designed(1.0)
    out = run_jump(robot_of(design), SimConfig(landing=Landing.NONE, sample_period=0.0))
    expected = float(design.F + design.m_l * design.constants.g)
    assert_allclose(out.peak_leg_load_stroke, expected, rtol=5e-3)


@pytest.mark.parametrize("landing", [Landing.LOCKED, Landing.BRAKE])
def test_landing_load_is_the_damped_contact_struck_by_the_landing_mass(landing):
    # A critically damped contact of stiffness K struck by mass m at speed v: its damper takes
    # the whole speed at first contact, 2 zeta v sqrt(K m), the peak (zeta = 1, exactly as
    # MuJoCo is set, robot.solref_for). Locked: the whole robot strikes; brake: the leg
    # strikes and the braked body follows it with at most F.
    design = designed(1.0)
    robot = robot_of(design)
    mass = float(design.M if landing == Landing.LOCKED else design.m_l)
    for stiffness in (robot.axial_stiffness, 4.0 * robot.axial_stiffness):
        out = run_jump(dataclasses.replace(robot, axial_stiffness=stiffness),
                       SimConfig(landing=landing, sample_period=0.0))
        assert out.status == Status.OK, out.message
        assert out.contact_stiffness == stiffness
        assert out.t_apex < out.t_touchdown < out.t_settled
        v_land = math.sqrt(2.0 * design.constants.g * out.h_max)  # from the apex, in free fall
        expected = 2.0 * v_land * math.sqrt(stiffness * mass)
        # (the weight and the brake add to this, 0.4 % at 1 m; the library's figure has them)
        assert abs(out.peak_leg_load_landing / expected - 1.0) < 0.01, (stiffness, expected)


@pytest.mark.parametrize("l, m_hat, j_hat", [(0.01, 0.2, 3.0), (0.01, 20.0, 0.05),
                                             (2.0, 0.2, 0.05), (2.0, 20.0, 3.0),
                                             (0.1, 1.9, 0.92)])
def test_both_landing_loads_are_the_design_library_s_predictions(l, m_hat, j_hat):
    # model.Design.P_land, 2 v_jum sqrt(k_leg m_l) + F + m_l g, and P_land_locked, 2 v_jum
    # sqrt(k_leg M) + M g: measured within 0.02 % and 0.07 % of them over l 1 cm-2 m, m^
    # 0.2-20, J^ 0.05-3 (the design's v_jum, not the measured one)
    design = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0]
    for landing, predicted in ((Landing.BRAKE, design.P_land),
                               (Landing.LOCKED, design.P_land_locked)):
        out = run_jump(robot_of(design), SimConfig(landing=landing, sample_period=0.0))
        assert out.status == Status.OK, out.message
        assert abs(out.peak_leg_load_landing / float(predicted) - 1.0) < 1e-3, landing


@pytest.mark.parametrize("landing", [Landing.LOCKED, Landing.BRAKE])
def test_landing_load_does_not_depend_on_the_timestep(landing):
    robot = robot_of(designed(1.0))
    default = run_jump(robot, SimConfig(landing=landing, sample_period=0.0))
    fine = run_jump(robot, SimConfig(landing=landing, sample_period=0.0,
                                     timestep=0.25 * default.timestep))
    assert fine.steps > 3 * default.steps
    assert_allclose(fine.peak_leg_load_landing, default.peak_leg_load_landing, rtol=1e-3)


@pytest.mark.parametrize("landing", [Landing.LOCKED, Landing.BRAKE])
@pytest.mark.parametrize("l, m_hat, j_hat", [(1.0, 1.9, 0.92), (0.01, 20.0, 0.05),
                                             (0.1, 20.0, 3.0)])
def test_landing_does_not_depend_on_the_flight_timestep(landing, l, m_hat, j_hat):
    # The coarse flight steps soften the end stop (MuJoCo holds a time constant >= 2 steps).
    # Held against it, the stroke sank in and was flung off when the fine steps resumed; the
    # fine steps before touchdown must leave the stroke as a fine flight would have. At 1 cm,
    # m^ = 20, J^ = 0.05 the braked landing load was once 70 % off, at 0.1 m, m^ = 20, J^ = 3
    # 14 % (bench/landing_loads.py).
    robot = robot_of(designed(l, j_hat, m_hat))
    default = run_jump(robot, SimConfig(landing=landing, sample_period=0.0))
    fine = run_jump(robot, SimConfig(landing=landing, sample_period=0.0,
                                     flight_timestep=default.flight_timestep / 30.0))
    assert default.status == fine.status == Status.OK, (default.message, fine.message)
    assert fine.flight_steps > 10 * default.flight_steps
    assert_allclose(default.peak_leg_load_landing, fine.peak_leg_load_landing, rtol=1e-4)
    assert abs(default.t_touchdown - fine.t_touchdown) < default.timestep
    assert_allclose(default.h_max, fine.h_max, rtol=1e-9)


def test_stroke_load_is_the_largest_of_every_step_whatever_the_sample_rate():
    # The ground takes the actuator's force as a step; its first step carries the stroke's
    # largest load (11 % over the steady one here). Read only where chunks of steps ended,
    # which samples decide too, the peak once moved by 11 % with the sample rate.
    robot = robot_of(designed(2.0, 0.05, 20.0))
    every_step = []
    dt = run_jump(robot, SimConfig(landing=Landing.NONE, sample_period=0.0)).timestep
    traced = run_jump(robot, SimConfig(landing=Landing.NONE, sample_period=0.5 * dt),
                      on_sample=every_step.append)
    every_step = [s for s in every_step if s.phase == Phase.STROKE]
    assert traced.status == Status.OK
    # a sample at the end of every step: fine ones, and the held leg's longer RK4 steps
    sim = JumpSimulation(robot, SimConfig(landing=Landing.NONE))
    longest = max(dt, sim.mid_stroke_dt * sim.scale.time)
    gaps = [b.time - a.time for a, b in zip(every_step, every_step[1:])]
    assert len(every_step) > 100 and max(gaps) <= longest * (1.0 + 1e-9)
    true_peak = max(s.leg_force for s in every_step)
    for period in (0.0, 1e-3, 3.7e-4):
        out = run_jump(robot, SimConfig(landing=Landing.NONE, sample_period=period))
        assert_allclose(out.peak_leg_load_stroke, true_peak, rtol=1e-12)


@pytest.mark.parametrize("landing", [Landing.LOCKED, Landing.BRAKE])
def test_settling_time_does_not_depend_on_the_sample_rate(landing):
    # Samples end chunks of steps; the settle checks once ran at every chunk's end, and
    # t_settled moved by 200 steps at 1 cm between 1 kHz and no samples.
    robot = robot_of(designed(0.01, 3.0, 0.2))
    runs = [run_jump(robot, SimConfig(landing=landing, flight_timestep=1e-4,
                                      sample_period=period)) for period in (0.0, 1e-3, 3.7e-4)]
    assert all(run.status == Status.OK for run in runs)
    for run in runs[1:]:
        assert abs(run.t_settled - runs[0].t_settled) < 1e-9
        assert_allclose(run.peak_leg_load_landing, runs[0].peak_leg_load_landing, rtol=1e-9)


def test_phases_come_in_order_and_samples_in_sim_time():
    phases, samples = [], []
    out = run_jump(robot_of(designed(0.1)), SimConfig(sample_period=1e-3),
                   on_sample=samples.append, on_phase=lambda s: phases.append(s.phase))
    assert out.status == Status.OK
    assert phases == [Phase.CROUCHED, Phase.STROKE, Phase.FLIGHT, Phase.LANDING, Phase.SETTLED]
    times = [s.time for s in samples]
    assert all(b > a for a, b in zip(times, times[1:]))
    assert abs((times[-1] - times[0]) / (len(times) - 1) - 1e-3) < 1e-4
    apex = max(s.com_height for s in samples)
    assert apex > samples[0].com_height


def test_real_time_factor_holds_every_sample_and_phase_to_the_wall_clock():
    # Noise can only slow a run down, so "never ahead of the wall clock" is safe to assert: each
    # sample and phase event waits for its own wall-clock time (at 1 kHz, not only at the
    # periodic checks, which left bursts of samples about 3 ms ahead at this robot's steps).
    seen, start = [], []

    def note(sample):
        seen.append((time.perf_counter() - start[0], sample.time, sample.phase))

    out = run_jump(robot_of(designed(0.1)), SimConfig(real_time_factor=1.0, landing=Landing.NONE,
                                                      sample_period=1e-3),
                   on_sample=note, on_phase=note,
                   on_start=lambda sim: start.append(time.perf_counter()))  # model built
    assert out.status == Status.OK, out.message
    assert {phase for _, _, phase in seen} >= {Phase.STROKE, Phase.FLIGHT}
    lead = max(sim_time - wall for wall, sim_time, _ in seen)
    assert lead < 1e-4, f"a sample {lead * 1e3:.2f} ms ahead of the wall clock"


def test_too_weak_an_actuator_is_a_no_jump_result():
    out = run_jump(robot_of(designed(0.1)), SimConfig(force_scale=0.2))
    assert out.status == Status.NO_JUMP
    assert "weight" in out.message


def test_divergence_is_a_result():
    # a 50 ms step on a 1 m robot whose stops have time constants of ~0.4 ms, undamped
    phases = []
    out = run_jump(robot_of(designed(1.0)), SimConfig(timestep=0.05, damping_ratio=0.001),
                   on_phase=lambda sample: phases.append(sample.phase))
    assert out.status == Status.DIVERGED
    assert phases[-1] == Phase.ENDED
    assert "mjWARN" in out.message


def test_cancel_midway():
    calls = []

    def stop():
        calls.append(1)
        return len(calls) > 3

    phases = []
    out = run_jump(robot_of(designed(0.01)), SimConfig(real_time_factor=0.0), should_stop=stop,
                   on_phase=lambda sample: phases.append(sample.phase))
    assert out.status == Status.CANCELLED
    assert out.steps > 0
    assert phases[0] == Phase.CROUCHED and phases[-1] == Phase.ENDED  # every run says it is over


@pytest.mark.parametrize("field, value", [("leg_length", float("nan")), ("force", -1.0),
                                          ("body_mass", 0.0), ("axial_stiffness", math.inf)])
def test_bad_robot_is_rejected(field, value):
    robot = dataclasses.replace(robot_of(designed(0.1)), **{field: value})
    out = run_jump(robot)
    assert out.status == Status.REJECTED
    assert out.message.startswith(field)


def test_tiny_robot_masses_are_far_from_mjminval():
    design = designed(0.01)
    sim = JumpSimulation(robot_of(design))
    assert float(design.M) < 1e-5  # the real robot is tiny ...
    assert min(sim.m_body, sim.m_leg) > 1e3 * mujoco.mjMINVAL  # ... the scaled model is not


@pytest.mark.parametrize("damping_ratio", [0.3, 1.0, 3.0])
def test_mujoco_constraints_have_the_leg_stiffness_at_any_damping(damping_ratio):
    # MuJoCo's own constraint rows (efc_KBIP: K = 1/(d tau zeta)^2 and impedance d): the mass
    # behind each row times d^2 K is the spring the motion feels (robot.solref_for, measured by
    # the test below); it must be E*A/l for contact and stop.
    design = designed(1.0)
    sim = JumpSimulation(robot_of(design), SimConfig(damping_ratio=damping_ratio))
    for _ in range(500):
        mujoco.mj_step(sim.model, sim.data)
    target = float(design.k_leg) / sim.scale.stiffness
    reduced = sim.m_body * sim.m_leg / (sim.m_body + sim.m_leg)
    kinds = set()
    for row in range(sim.data.nefc):
        k, _, d, _ = sim.data.efc_KBIP[row]
        kind = sim.data.efc_type[row]
        if kind == mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT:
            assert_allclose(reduced * d * d * k, target, rtol=1e-9)
        else:  # MuJoCo's blend of a contact is CONTACT_MASS_RATIO stronger (robot.py)
            assert_allclose(1.0 * d * d * k * CONTACT_MASS_RATIO, target, rtol=1e-9)
        kinds.add(int(kind))
    assert kinds == {int(mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT),
                     int(mujoco.mjtConstraint.mjCNSTR_CONTACT_FRICTIONLESS)}


def _mass_on_a_contact(contact: GroundContact, mass: float, dt: float):
    """A mass on a slide joint above a plane, both geoms with this contact, gravity 1."""
    solref = contact.solref(mass, 0.0, stroke_held=False)  # one body: the leg alone
    impedance = contact.solimp
    spec = mujoco.MjSpec()
    spec.option.timestep, spec.option.gravity = dt, [0.0, 0.0, -1.0]
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1.0, 1.0, 0.1], condim=1,
                            solref=solref, solimp=impedance)
    body = spec.worldbody.add_body(pos=[0.0, 0.0, 0.1])
    body.explicitinertial, body.mass, body.inertia = True, mass, [1.0, 1.0, 1.0]
    body.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1, 0.0, 0.0], condim=1,
                  solref=solref, solimp=impedance)
    model = spec.compile()
    return model, mujoco.MjData(model)


@pytest.mark.parametrize("impedance", [CONSTRAINT_IMPEDANCE, FOOT_IMPEDANCE])
@pytest.mark.parametrize("zeta", [0.05, 0.2])
def test_a_contact_has_the_spring_and_damping_ratio_asked_for(zeta, impedance):
    # A mass on the sim's kinds of contact (the column's hard one, the foot's pad) rings about
    # its rest: the period and the log decrement of its first swings are the stiffness and
    # damping ratio it really has.
    stiffness, mass, dt = 1000.0, 1.0, 2e-5  # any units; the swing settles within 20 s
    model, data = _mass_on_a_contact(GroundContact(stiffness, zeta, impedance), mass, dt)
    heights = []
    for _ in range(1_000_000):
        mujoco.mj_step(model, data)
        heights.append(float(data.qpos[0]))
    rest = heights[-1]
    swing = [h - rest for h in heights]
    peaks = [i for i in range(1, len(swing) - 1)
             if swing[i - 1] < swing[i] >= swing[i + 1] and swing[i] > 0.0]
    first, second = peaks[1], peaks[2]
    decrement = math.log(swing[first] / swing[second])
    measured_zeta = decrement / math.sqrt(4.0 * math.pi ** 2 + decrement ** 2)
    omega = 2.0 * math.pi / ((second - first) * dt) / math.sqrt(1.0 - measured_zeta ** 2)
    assert measured_zeta == pytest.approx(zeta, rel=1e-3)
    assert mass * omega ** 2 == pytest.approx(stiffness, rel=1e-3)


def test_a_foot_pad_deflects_under_its_load_as_a_spring_and_the_hard_contact_does_not():
    # What a pad stores during the push is F^2 / 2k only if it sinks F / k under F: the foot's
    # contact (FOOT_IMPEDANCE) does; the column's hard contact passes most of a load straight
    # into the ground (robot.py), sinking a hundredth as far.
    stiffness, mass, dt = 1000.0, 1.0, 2e-4
    sunk = {}
    for impedance in (FOOT_IMPEDANCE, CONSTRAINT_IMPEDANCE):
        model_, data = _mass_on_a_contact(GroundContact(stiffness, 1.0, impedance), mass, dt)
        for _ in range(50_000):  # 10 s, 50 time constants
            mujoco.mj_step(model_, data)
        sunk[impedance] = -float(data.qpos[0])
    assert sunk[FOOT_IMPEDANCE] == pytest.approx(mass * 1.0 / stiffness, rel=1e-3)
    assert sunk[CONSTRAINT_IMPEDANCE] < 0.02 * sunk[FOOT_IMPEDANCE]


@pytest.mark.parametrize("l, m_hat, j_hat, foot", [(1.0, 1.9, 0.92, 0.0), (0.01, 20.0, 0.05, 0.0),
                                                   (2.0, 0.2, 3.0, 0.0), (0.1, 1.9, 0.92, 0.1)])
def test_the_crouch_starts_where_the_standing_robot_settles_and_stays_there(l, m_hat, j_hat, foot):
    # The rest is computed (Newton on MuJoCo's forces), not simulated: it must be the state a
    # long simulation of the standing robot settles to, and stepping from it must not move it;
    # to 1e-5 of the depth, as a foot's pad stands only to that (its solver leaves the pad
    # trembling by ~2e-6 of its deflection; the column's hard contact, by ~1e-12).
    design = designed(l, j_hat, m_hat)
    robot = dataclasses.replace(robot_of(design), foot_stiffness=foot * float(design.k_leg))
    config = SimConfig(landing=Landing.NONE, sample_period=0.0)
    settled = JumpSimulation(robot, config)
    settled.push(False)
    contact = settled.time_scales.contact
    # 400 contact time constants: the foot's pad rings longer than the column's hard contact
    mujoco.mj_step(settled.model, settled.data, nstep=math.ceil(400.0 * contact / settled.dt))
    placed = JumpSimulation(robot, config)
    placed.push(False)
    stand(placed)
    depth = abs(settled.leg_height()) + abs(settled.stroke())
    assert depth > 0.0  # the weight presses the leg into the ground and the body onto its stop
    assert placed.leg_height() == pytest.approx(settled.leg_height(), rel=1e-5)
    assert placed.stroke() == pytest.approx(settled.stroke(), rel=1e-5)
    start = (placed.leg_height(), placed.stroke())
    mujoco.mj_step(placed.model, placed.data, nstep=math.ceil(20.0 * contact / placed.dt))
    assert abs(placed.leg_height() - start[0]) + abs(placed.stroke() - start[1]) < 1e-5 * depth
    assert abs(placed.leg_speed()) + abs(placed.stroke_speed()) < 1e-5 * depth / placed.dt


def test_a_slow_paced_run_is_cancelled_at_once_and_too_slow_a_pace_is_refused():
    # a thousandth of real time holds each step for long stretches of wall time; the pacer
    # sleeps in slices and asks between them
    asked = []

    def stop() -> bool:
        asked.append(time.perf_counter())
        return len(asked) > 3

    start = time.perf_counter()
    out = run_jump(robot_of(designed(1.0)), SimConfig(real_time_factor=1e-3), should_stop=stop)
    assert out.status == Status.CANCELLED
    assert time.perf_counter() - start < 5.0
    with pytest.raises(ValueError, match="real_time_factor"):
        SimConfig(real_time_factor=1e-7).check()


def test_a_robot_that_could_rise_more_than_a_thousand_leg_lengths_is_refused_at_once():
    start = time.perf_counter()
    out = run_jump(robot_of(designed(0.1, 1e6, 1.9)), SimConfig())
    assert out.status == Status.REJECTED and "leg lengths" in out.message, out.message
    assert time.perf_counter() - start < 1.0
    assert run_jump(robot_of(designed(0.1, 300.0, 1.9)),
                    SimConfig(landing=Landing.NONE)).status == Status.OK


@pytest.mark.parametrize("landing", [Landing.BRAKE, Landing.LOCKED])
def test_the_landings_largest_load_comes_with_the_state_it_was_met_in(landing):
    out = run_jump(robot_of(designed(0.1)), SimConfig(landing=landing))
    peak = out.landing_peak
    assert peak is not None and peak.phase == Phase.LANDING
    assert peak.leg_force == pytest.approx(out.peak_leg_load_landing, rel=1e-12)
    assert out.t_touchdown <= peak.time < out.t_settled
    assert run_jump(robot_of(designed(0.1)), SimConfig(landing=Landing.NONE)).landing_peak is None
