"""`jumpctl jump --render FILE.png|gif|mp4`: the jump rendered offscreen (MuJoCo's Renderer;
headless with MUJOCO_GL=osmesa), as a filmstrip with a plot of body, leg and centre-of-mass
height against time, or as a video."""

from __future__ import annotations

import dataclasses
import math
import os

os.environ.setdefault("MUJOCO_GL", "osmesa")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image, ImageDraw, ImageFont  # noqa: E402 (matplotlib's own dependency)

from jump_sim_pkg.core.outcome import LANDING_NAMES, Sample  # noqa: E402
from jump_sim_pkg.core.jump import JumpOutcome, SimConfig, run_jump  # noqa: E402
from jump_sim_pkg.core.simulation import JumpSimulation  # noqa: E402
from jump_sim_pkg.core.geometry import BODY_HALF_SIZE  # noqa: E402
from jump_sim_pkg.core.robot import RobotSpec  # noqa: E402

SUFFIXES = (".png", ".gif", ".mp4")  # filmstrip and plot; videos
FRAME_WIDTH, FRAME_HEIGHT = 240, 400  # [px] a filmstrip frame
SAMPLES = 800  # state samples over the run, for the height plot [-]
VIDEO_WIDTH, VIDEO_HEIGHT = 480, 640  # [px], multiples of 16 for H.264
VIDEO_FPS = 30  # [frames/s]
MAX_VIDEO_FRAMES = 3000  # [frames] 100 s of video
MIN_SLOW_MOTION, MAX_SLOW_MOTION = 0.01, 1000.0  # [-]


class VideoTooLong(ValueError):
    """The video would take more than MAX_VIDEO_FRAMES frames."""


def robot_of_report(design: dict) -> RobotSpec:
    return RobotSpec(leg_length=design["l"], stroke=design["l_acc"], leg_diameter=design["d"],
                     body_mass=design["m_b"], leg_mass=design["m_l"], force=design["F"],
                     axial_stiffness=design["k_leg"], gravity=design["g"],
                     foot_stiffness=design.get("k_foot", 0.0),
                     foot_damping_ratio=design.get("zeta_foot", 1.0))


def config_of_report(sim: dict, sample_period: float, robot: RobotSpec) -> SimConfig:
    """The reported run's configuration. Its timestep is handed on only if it was not the
    policy's for this robot: a given timestep is used throughout, where the policy's run
    takes longer steps in mid-stroke (simulation.MID_STROKE_STEPS)."""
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


class _Film:
    """Frames of one run from MuJoCo's offscreen renderer, with what a reader needs drawn into
    the scene: a ground line, a length scale, the actuator (a rod from the column's top to the
    body), the robot's centre of mass (a black dot beside it) and the predicted apex of that
    centre of mass (a green line); no shadows or reflections, which read as parts."""

    def __init__(self, sim, width: int, height: int, design: dict, apex: float) -> None:
        l = design["l"]
        self._sim, self._width, self._height = sim, width, height
        self._unit = sim.scale.length  # [m] a model length unit (the model is in leg lengths)
        # the scene spans the ground to above the highest apex
        self._top = 1.0 + design["l_acc"] / l + max(design["h_max"], apex) / l + 0.3
        model = sim.model
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self._renderer = mujoco.Renderer(model, height, width)
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            self._renderer.scene.flags[flag] = False
        camera = mujoco.MjvCamera()
        camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        camera.lookat[:] = [0.0, 0.0, 0.5 * self._top]
        camera.distance = 1.35 * self._top + 1.0
        camera.azimuth, camera.elevation = 90.0, -5.0
        self._camera = camera
        # half the width the camera sees at the robot [leg lengths]
        tan = math.tan(math.radians(0.5 * model.vis.global_.fovy))
        self._half_width = camera.distance * tan * width / height
        self._apex = apex / self._unit  # [leg lengths] the predicted apex of the CoM
        self._scale = _round_length(0.4 * self._top * self._unit)  # [m] the scale bar's
        self._leg, self._body = model.body("leg").id, model.body("body").id
        self._box = BODY_HALF_SIZE  # [leg lengths] the drawn body's half height

    def close(self) -> None:
        self._renderer.close()

    def frame(self, com_height: float, lines: list[str]) -> np.ndarray:
        """The scene now, with the robot's CoM at com_height [m] and `lines` of text at the
        top-left; an RGB array."""
        renderer = self._renderer
        renderer.update_scene(self._sim.data, camera=self._camera)
        scene = renderer.scene
        data = self._sim.data
        leg_top = data.xpos[self._leg] + [0.0, 0.0, 1.0]  # the column, one leg length up
        body_bottom = data.xpos[self._body] - [0.0, 0.0, self._box]
        x_scale, x_dot = -0.75 * self._half_width, 0.45 * self._half_width
        com = com_height / self._unit
        self._add(scene, mujoco.mjtGeom.mjGEOM_LINE, 3.0, [-self._half_width, 0.0, 0.0],
                  [self._half_width, 0.0, 0.0], [0.15, 0.15, 0.15, 1.0])  # the ground
        self._add(scene, mujoco.mjtGeom.mjGEOM_LINE, 4.0, [x_scale, 0.0, 0.0],
                  [x_scale, 0.0, self._scale / self._unit], [0.1, 0.1, 0.1, 1.0])
        self._add(scene, mujoco.mjtGeom.mjGEOM_LINE, 2.0, [0.25 * self._half_width, 0.0,
                                                         self._apex],
                  [0.65 * self._half_width, 0.0, self._apex], [0.1, 0.6, 0.2, 1.0])
        if body_bottom[2] > leg_top[2] + 1e-9:  # the stroke open: the actuator shows
            self._add(scene, mujoco.mjtGeom.mjGEOM_CAPSULE, 0.006 * self._top, leg_top,
                      body_bottom, [0.95, 0.8, 0.1, 1.0])
        if scene.ngeom < scene.maxgeom:
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE,
                                np.array([0.012 * self._top, 0.0, 0.0]),
                                np.array([x_dot, 0.0, com]),
                                np.eye(3).ravel(), np.array([0.0, 0.0, 0.0, 1.0], np.float32))
            scene.ngeom += 1
        image = Image.fromarray(renderer.render())
        draw = ImageDraw.Draw(image)
        font = ImageFont.load_default(size=max(11, self._height // 40))
        line_height = 1.3 * font.size
        # white with a black outline: readable on the dark sky and on the light ground
        text = {"fill": (255, 255, 255), "font": font, "stroke_width": 2,
                "stroke_fill": (0, 0, 0)}
        for k, line in enumerate(lines):
            draw.text((6, 4 + k * line_height), line, **text)
        u, v = self._pixel([x_scale, 0.0, self._scale / self._unit])
        draw.text((u + 6, v), f"{self._scale:g} m", **text)
        return np.asarray(image)

    def _add(self, scene, kind, width: float, start, end, rgba) -> None:
        if scene.ngeom >= scene.maxgeom:
            return  # a full scene: the decoration is left out, the robot never
        geom = scene.geoms[scene.ngeom]
        mujoco.mjv_initGeom(geom, kind, np.zeros(3), np.zeros(3), np.eye(3).ravel(),
                            np.array(rgba, np.float32))
        mujoco.mjv_connector(geom, kind, width, np.array(start, float), np.array(end, float))
        scene.ngeom += 1

    def _pixel(self, point) -> tuple[float, float]:
        """Where a point of the scene [leg lengths] is in the image [px]: the free camera's
        pinhole projection (MuJoCo's fovy is the vertical field of view)."""
        c = self._camera
        az, el = math.radians(c.azimuth), math.radians(c.elevation)
        forward = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az),
                            math.sin(el)])
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        p = np.asarray(point, float) - (np.asarray(c.lookat) - c.distance * forward)
        focal = 0.5 * self._height / math.tan(math.radians(0.5 * self._sim.model.vis.global_.fovy))
        depth = p @ forward
        return (0.5 * self._width + focal * (p @ right) / depth,
                0.5 * self._height - focal * (p @ up) / depth)


def _round_length(most: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is at most `most` [m]."""
    power = 10.0 ** math.floor(math.log10(most))
    return max(step * power for step in (1.0, 2.0, 5.0) if step * power <= most)


def predicted_apex(design: dict, crouched_com: float) -> float:
    """Height of the robot's centre of mass at the predicted apex [m]: at lift-off the stroke
    is open by l_acc (the body's share of the mass raised it by m_b/M of that) and the foot on
    the ground; h_max above that."""
    return crouched_com + design["m_b"] / design["M"] * design["l_acc"] + design["h_max"]


def _checked_suffix(path: str, slow_motion: float) -> str:
    """The file's suffix, lower case, once it and `slow_motion` are checked: a bad argument is
    refused before the run, not after it."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in SUFFIXES:
        raise ValueError(f"--render {path!r}: must end in one of {', '.join(SUFFIXES)}")
    if not (math.isfinite(slow_motion) and MIN_SLOW_MOTION <= slow_motion <= MAX_SLOW_MOTION):
        raise ValueError(f"--slow-motion: {MIN_SLOW_MOTION:g} to {MAX_SLOW_MOTION:g}, "
                         f"got {slow_motion!r}")
    return suffix


def _schedule(sim_report: dict, slow_motion: float,
              video: bool) -> tuple[list[tuple[str | None, float]], float]:
    """The frames wanted, (label or None, sim time [s]) each, and the state sample period [s]:
    a video's every frame period of sim time, a filmstrip's at the phase events (frame_times)
    with SAMPLES samples for its height plot."""
    duration = max(sim_report["t_settled"], sim_report["t_apex"])
    if video:
        frame_period = 1.0 / (VIDEO_FPS * slow_motion)  # [s] of sim time
        count = math.ceil(duration / frame_period) + 1
        if count > MAX_VIDEO_FRAMES:
            raise VideoTooLong(f"--slow-motion {slow_motion:g}: {duration:.3g} s of sim time "
                               f"would take {count} frames at {VIDEO_FPS} fps; at most "
                               f"{MAX_VIDEO_FRAMES} (a smaller --slow-motion)")
        return [(None, k * frame_period) for k in range(count)], frame_period
    return frame_times(sim_report), max(duration / SAMPLES, 1e-9)


def _caption(sample: Sample, slow_motion: float) -> list[str]:
    """A video frame's text: its time and speed, its phase and a key to the drawn marks, since
    a video has no figure around it to say them."""
    return [f"t = {sample.time:.4f} s" + (f", {slow_motion:g}x slow motion"
                                          if slow_motion != 1.0 else ", real time"),
            f"phase: {sample.phase.name.lower()}",
            "black dot: centre of mass; green line: its predicted apex"]


def render_jump(report: dict, path: str,
                slow_motion: float = 1.0) -> tuple[JumpOutcome, list[tuple[str, float]]]:
    """Re-run the reported jump locally with the node's settings and film it: a filmstrip and
    a height plot (FILE.png), or a video (FILE.gif, FILE.mp4) at `slow_motion` times slower
    than real time.

    The run is deterministic: same model, timestep and settings as the sim node's, so its
    measured h_max is the node's (printed on the figure for comparison). Returns the re-run's
    outcome and the frames filmed: (label, sim time [s]) each.
    """
    video = _checked_suffix(path, slow_motion) != ".png"
    design, sim_report = report["design"], report["sim"]
    wanted, sample_period = _schedule(sim_report, slow_motion, video)
    robot = robot_of_report(design)
    config = config_of_report(sim_report, sample_period, robot)
    samples, frames, context = [], [], {}
    width, height = (VIDEO_WIDTH, VIDEO_HEIGHT) if video else (FRAME_WIDTH, FRAME_HEIGHT)

    def on_start(sim) -> None:
        context["sim"] = sim

    def film(label, sample) -> None:
        if "film" not in context:  # the first sample: the crouched CoM sets the apex line
            context["apex"] = predicted_apex(design, sample.com_height)
            context["film"] = _Film(context["sim"], width, height, design, context["apex"])
        lines = _caption(sample, slow_motion) if video else []
        frames.append((label or sample.phase.name.lower(), sample.time,
                       context["film"].frame(sample.com_height, lines)))

    def on_sample(sample) -> None:
        samples.append(sample)
        while len(frames) < len(wanted) and sample.time >= wanted[len(frames)][1]:
            film(wanted[len(frames)][0], sample)

    try:
        outcome = run_jump(robot, config, on_sample=on_sample, on_start=on_start)
        # The run ends the moment it settles, before the sample that would film it: the
        # frames still wanted (settled) show the state it ended in.
        if samples and not video:
            for label, _ in wanted[len(frames):]:
                film(label, dataclasses.replace(samples[-1], time=outcome.sim_time))
    finally:
        if "film" in context:
            context["film"].close()
    if video:
        _write_video(path, [image for _, _, image in frames])
    else:
        _draw(path, design, sim_report, outcome, samples, frames, context.get("apex"))
    return outcome, [(label, t) for label, t, _ in frames]


def _write_video(path: str, images: list[np.ndarray]) -> None:
    """The frames as an animated GIF (looping) or an H.264 MP4, at VIDEO_FPS (imageio)."""
    import imageio.v2 as imageio
    if path.lower().endswith(".gif"):
        imageio.mimwrite(path, images, format="GIF", duration=1000.0 / VIDEO_FPS, loop=0)
    else:
        imageio.mimwrite(path, images, format="FFMPEG", fps=VIDEO_FPS, codec="libx264",
                         quality=7, macro_block_size=16)


def _draw(path, design, sim_report, outcome, samples, frames, apex) -> None:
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
    if apex is not None:
        ax.axhline(apex, color="C2", lw=1.0, label="its predicted apex")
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
