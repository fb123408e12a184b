"""`jumpctl jump --render FILE.png`: a filmstrip of the jump rendered offscreen and a plot of
body and leg height against time (MuJoCo Renderer; headless with MUJOCO_GL=osmesa)."""

from __future__ import annotations

import dataclasses
import os

os.environ.setdefault("MUJOCO_GL", "osmesa")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from jump_sim_pkg.report import LANDING_NAMES  # noqa: E402
from jump_sim_pkg.jump import JumpOutcome, JumpSimulation, SimConfig, run_jump  # noqa: E402
from jump_sim_pkg.robot import RobotSpec  # noqa: E402

FRAME_WIDTH, FRAME_HEIGHT = 240, 400  # [px]
SAMPLES = 800  # state samples over the run, for the height plot [-]


def robot_of_report(design: dict) -> RobotSpec:
    return RobotSpec(leg_length=design["l"], stroke=design["l_acc"], leg_diameter=design["d"],
                     body_mass=design["m_b"], leg_mass=design["m_l"], force=design["F"],
                     axial_stiffness=design["k_leg"], gravity=design["g"],
                     foot_stiffness=design.get("k_foot", 0.0),
                     foot_damping_ratio=design.get("zeta_foot", 1.0))


def config_of_report(sim: dict, sample_period: float, robot: RobotSpec) -> SimConfig:
    """The reported run's configuration. Its timestep is handed on only if it was not the
    policy's for this robot: a given timestep is used throughout, where the policy's run
    takes longer steps in mid-stroke (jump.MID_STROKE_STEPS)."""
    s = sim["settings"]
    config = SimConfig(force_scale=s["force_scale"], timestep=0.0,
                       flight_timestep=s["flight_timestep"],
                       landing=LANDING_NAMES[s["landing_mode"]],
                       damping_ratio=s["contact_damping_ratio"], sample_period=sample_period)
    policy = JumpSimulation(robot, config)
    if s["timestep"] != policy.dt * policy.scale.time:
        config = dataclasses.replace(config, timestep=s["timestep"])
    return config


def frame_times(sim: dict) -> list[tuple[str, float]]:
    """The instants of the filmstrip: each phase event, and half way between the main ones."""
    t = {k: sim[k] for k in ("t_stroke_start", "t_catch", "t_liftoff", "t_apex",
                             "t_touchdown", "t_settled")}
    frames = [("crouched", 0.5 * t["t_stroke_start"]),
              ("stroke", 0.5 * (t["t_stroke_start"] + t["t_catch"])),
              ("lift-off", t["t_liftoff"]),
              ("rising", 0.5 * (t["t_liftoff"] + t["t_apex"])),
              ("apex", t["t_apex"])]
    if t["t_touchdown"] > 0.0:
        frames += [("falling", 0.5 * (t["t_apex"] + t["t_touchdown"])),
                   ("touchdown", t["t_touchdown"]), ("settled", t["t_settled"])]
    return frames


def render_jump(report: dict, path: str) -> tuple[JumpOutcome, list[tuple[str, float]]]:
    """Re-run the reported jump locally with the node's settings, film it and plot it.

    The run is deterministic: same model, timestep and settings as the sim node's, so its
    measured h_max is the node's (printed on the figure for comparison). Returns the re-run's
    outcome and the frames filmed: (label, sim time [s]) each.
    """
    design, sim_report = report["design"], report["sim"]
    duration = max(sim_report["t_settled"], sim_report["t_apex"])
    robot = robot_of_report(design)
    config = config_of_report(sim_report, max(duration / SAMPLES, 1e-9), robot)
    wanted = frame_times(sim_report)
    samples, frames, context = [], [], {}
    top = (1.0 + design["l_acc"] / design["l"] + sim_report["h_max"] / design["l"] + 0.3)

    def on_start(sim) -> None:
        context["sim"] = sim
        context["renderer"] = mujoco.Renderer(sim.model, FRAME_HEIGHT, FRAME_WIDTH)
        camera = mujoco.MjvCamera()
        camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        camera.lookat[:] = [0.0, 0.0, 0.5 * top]
        camera.distance = 1.35 * top + 1.0
        camera.azimuth, camera.elevation = 90.0, -5.0
        context["camera"] = camera

    def film(label: str, t: float) -> None:
        renderer = context["renderer"]
        renderer.update_scene(context["sim"].data, camera=context["camera"])
        frames.append((label, t, renderer.render().copy()))

    def on_sample(sample) -> None:
        samples.append(sample)
        while len(frames) < len(wanted) and sample.time >= wanted[len(frames)][1]:
            film(wanted[len(frames)][0], sample.time)

    try:
        outcome = run_jump(robot, config, on_sample=on_sample,
                           on_start=on_start)
        # The run ends the moment it settles, before the sample that would film it: the
        # frames still wanted (settled) show the state it ended in.
        for label, _ in wanted[len(frames):]:
            film(label, outcome.sim_time)
    finally:
        if "renderer" in context:
            context["renderer"].close()
    _draw(path, design, sim_report, outcome, samples, frames)
    return outcome, [(label, t) for label, t, _ in frames]


def _draw(path, design, sim_report, outcome, samples, frames) -> None:
    fig = plt.figure(figsize=(2.0 * max(len(frames), 4), 7.5))
    grid = fig.add_gridspec(2, max(len(frames), 1), height_ratios=[1.3, 1.0])
    for k, (label, t, image) in enumerate(frames):
        ax = fig.add_subplot(grid[0, k])
        ax.imshow(image)
        ax.set_title(f"{label}\nt = {t:.4g} s", fontsize=9)
        ax.axis("off")
    ax = fig.add_subplot(grid[1, :])
    t = np.array([s.time for s in samples])
    ax.plot(t, [s.body_height for s in samples], "C3-", label="body centre of mass")
    ax.plot(t, [s.leg_height for s in samples], "C0-", label="leg foot")
    ax.plot(t, [s.com_height for s in samples], "k--", lw=0.8, label="robot centre of mass")
    # catch and lift-off can be a few steps apart: their labels go either side of their lines
    for key, name, side in (("t_catch", "catch", "right"), ("t_liftoff", "lift-off", "left"),
                            ("t_apex", "apex", "right"), ("t_touchdown", "touchdown", "right")):
        if sim_report[key] > 0.0:
            ax.axvline(sim_report[key], color="0.6", lw=0.8, ls=":")
            ax.annotate(name, (sim_report[key], ax.get_ylim()[1]), fontsize=8, rotation=90,
                        va="top", ha=side)
    ax.set_xlabel("sim time [s]")
    ax.set_ylabel("height above ground [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="center right", fontsize=8)
    ax.set_title(f"l = {design['l']:g} m, M = {design['M']:.4g} kg, F = {design['F']:.4g} N: "
                 f"h_max predicted {design['h_max']:.5g} m, sim node {sim_report['h_max']:.5g} m, "
                 f"this re-run {outcome.h_max:.5g} m", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
