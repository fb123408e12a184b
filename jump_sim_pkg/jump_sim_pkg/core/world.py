"""The world that the sim node's simulation_interfaces serve (ros/world_services.py): a robot
spawned from a resource (spawn.py), stepped by MuJoCo one physics step (the robot's model's
timestep) at a time, its stroke force held at the newest outside command, its state read by
name. The jump action's runs build robots of their own; the world is what a user's own
controller and the standard's calls drive. Pure MuJoCo and Python, no ROS.

One robot at a time: the sim's physics, its timestep and its contact are tuned to one robot,
and a second would share neither."""

from __future__ import annotations

import dataclasses
import enum
import math
import re
import threading
from typing import Callable, Optional

import mujoco
import numpy as np

from jump_sim_pkg.core import spawn
from jump_sim_pkg.core.simulation import WARNING_NAMES
from jump_sim_pkg.core.spawn import SpawnRefused

# What ResetSimulation's scope bits ask for (the standard's values): 0 and 255 ask for all.
SCOPE_TIME, SCOPE_STATE, SCOPE_SPAWNED = 1, 2, 4
SCOPE_ALL = 255
# An entity's name: a ROS name token, so that NAME/leg and NAME/body name its links.
NAME_PATTERN = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
LINKS = ("leg", "body")  # the robot's links; the entity's own state is its root link's, leg
# A spawn pose's orientation may differ from the upright one by this much (quaternion norm):
# the robot's joints are vertical slides, it cannot stand any other way.
UPRIGHT_TOLERANCE = 1e-9  # [-]


class SimState(enum.IntEnum):
    """The world's simulation state, by the standard's values (SimulationState.msg)."""

    STOPPED = 0
    PLAYING = 1
    PAUSED = 2


class WorldError(Exception):
    """A world call refused: `code` is the standard's result (INCORRECT_STATE, NOT_FOUND,
    OPERATION_FAILED, FEATURE_UNSUPPORTED), the message says why."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code


@dataclasses.dataclass
class LinkState:
    """A link's ground truth in the world frame, SI: its frame's position [m] and orientation
    (w, x, y, z), its linear [m/s] and angular [rad/s] velocity, its linear [m/s^2] and angular
    [rad/s^2] acceleration."""

    position: tuple
    orientation: tuple
    linear: tuple
    angular: tuple
    linear_acceleration: tuple
    angular_acceleration: tuple


class Entity:
    """A spawned robot: its MuJoCo model and data, its named joints, links and actuator, the
    state it was spawned in, and its stroke command [N] (held until the next)."""

    def __init__(self, name: str, namespace: str, kind: str, model: mujoco.MjModel,
                 position: tuple[float, float, float]) -> None:
        self.name, self.namespace, self.kind = name, namespace, kind
        self.model, self.data = model, mujoco.MjData(model)
        joint = {n: model.joint(n) for n in spawn.JOINTS}
        self.q = {n: int(j.qposadr[0]) for n, j in joint.items()}
        self.v = {n: int(j.dofadr[0]) for n, j in joint.items()}
        # the links: the bodies the joints move (leg_z the leg, stroke the body), whatever an
        # MJCF names them
        self.links = {link: int(model.jnt_bodyid[model.joint(joint).id])
                      for link, joint in zip(LINKS, spawn.JOINTS)}
        self._push = model.actuator(spawn.ACTUATOR).id
        # A motor (MuJoCo's general actuator with a velocity bias, robot._add_motor) takes a
        # current command, as command_stroke does: ctrl the direction, the force range its size.
        self.motor = float(model.actuator_biasprm[self._push][2]) < 0.0
        self.force_limit = self._limit()  # [N]
        # the robot stands where the pose puts it, on the ground plane
        model.body_pos[self.links["leg"]][:2] += position[:2]
        self.data.qpos[self.q["leg_z"]] = position[2]
        mujoco.mj_forward(model, self.data)
        self._start = self._state()
        self.command = 0.0  # [N]
        self.commands = self.clipped = 0

    def _limit(self) -> float:
        """The most the push gives [N]: its force range where it is limited (a motor's current
        limit); else the design force F, the force range of the robot's `brake`; else the
        push's control range times its gain (an MJCF of other making)."""
        m, i = self.model, self._push
        if m.actuator_forcelimited[i]:
            return float(np.max(np.abs(m.actuator_forcerange[i])))
        brake = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "brake")
        if brake >= 0 and m.actuator_forcelimited[brake]:
            return float(np.max(np.abs(m.actuator_forcerange[brake])))
        return float(np.max(np.abs(m.actuator_ctrlrange[i])) * abs(m.actuator_gainprm[i][0]))

    def _state(self) -> np.ndarray:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, state, spec)
        return state

    def _set_state(self, state: np.ndarray) -> None:
        mujoco.mj_setState(self.model, self.data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        self.data.warning.number[:] = 0
        mujoco.mj_forward(self.model, self.data)

    def reset(self) -> None:
        """Back to the state it was spawned in, its command 0 (time aside: the world's)."""
        self._set_state(self._start)
        self.command = 0.0
        self._apply()

    def offer(self, force: float) -> None:
        """An outside command [N] (already checked finite): held from the next step on."""
        self.command = force
        self.commands += 1
        self.clipped += abs(force) > self.force_limit

    def _apply(self) -> None:
        d, i, force = self.data, self._push, self.command
        if self.motor:  # a current-mode driver: the direction at full voltage, the size its limit
            size = min(abs(force), self.force_limit)
            d.ctrl[i] = math.copysign(1.0, force) if force else 0.0
            self.model.actuator_forcerange[i] = [-size, size]
        else:
            gain = float(self.model.actuator_gainprm[i][0])
            d.ctrl[i] = min(max(force, -self.force_limit), self.force_limit) / gain

    def step(self, steps: int) -> None:
        """`steps` MuJoCo steps at the held command; Diverged-like WorldError (the state as it
        was before, restored) where MuJoCo warns or the state is not finite."""
        before = self._state()
        self._apply()
        mujoco.mj_step(self.model, self.data, nstep=steps)
        counts = self.data.warning.number
        if counts.any() or not (np.isfinite(self.data.qpos).all()
                                and np.isfinite(self.data.qvel).all()):
            names = [WARNING_NAMES[i] for i, n in enumerate(counts) if n and i in WARNING_NAMES]
            self._set_state(before)
            raise WorldError("OPERATION_FAILED", f"the simulation of {self.name} diverged "
                             f"({', '.join(names) or 'a state not finite'}): its state is "
                             "back where this step began")

    def joints(self) -> tuple[list, list, list]:
        """/joint_states' positions [m], velocities [m/s] and efforts [N] of leg_z and stroke:
        the foot's height and the ground's force on it; the stroke and the actuator's force."""
        d, q, v = self.data, self.q, self.v
        return ([float(d.qpos[q[n]]) for n in spawn.JOINTS],
                [float(d.qvel[v[n]]) for n in spawn.JOINTS],
                [float(d.qfrc_constraint[v["leg_z"]]), float(d.qfrc_actuator[v["stroke"]])])

    def link_state(self, link: str) -> LinkState:
        """A link's pose, twist and acceleration in the world frame (MuJoCo's, at its frame)."""
        m, d, body = self.model, self.data, self.links[link]
        mujoco.mj_rnePostConstraint(m, d)  # the bodies' accelerations, cacc
        velocity, acceleration = np.zeros(6), np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_XBODY, body, velocity, 0)
        mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_XBODY, body, acceleration, 0)
        # MuJoCo's body accelerations include -gravity (what an accelerometer reads): the
        # ground truth is that plus gravity
        linear_acceleration = acceleration[3:] + m.opt.gravity
        as_tuple = lambda a: tuple(float(x) for x in a)  # noqa: E731
        return LinkState(as_tuple(d.xpos[body]), as_tuple(d.xquat[body]),
                         as_tuple(velocity[3:]), as_tuple(velocity[:3]),
                         as_tuple(linear_acceleration), as_tuple(acceleration[:3]))

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)


class World:
    """The spawned robot (at most one), the simulation state and the world's sim time [s]
    (which the sim node's jumps share). The methods that change or read the robot take `lock`
    (reentrant): the service callbacks and the thread that steps call them from different
    threads; a caller that must do more under it (publish what it stepped) takes it too."""

    def __init__(self, build_model: Callable) -> None:
        self._build_model = build_model  # a RobotSpec's SI model (export.si_model)
        self.entity: Optional[Entity] = None
        self.state = SimState.STOPPED
        self.time = 0.0  # [s]
        self.lock = threading.RLock()

    def spawn(self, name: str, allow_renaming: bool, uri: str, text: str, namespace: str,
              position: tuple, orientation: tuple, frame: str) -> Entity:
        """The robot of a resource at a pose (position [m]; orientation w, x, y, z) in `frame`;
        SpawnRefused with the standard's code where anything is wrong."""
        kind, content = spawn.read(uri, text)
        model, own_name = spawn.build(kind, content, self._build_model)
        position = _checked_pose(position, orientation, frame)
        with self.lock:
            name = self._name_for(name, own_name, allow_renaming)
            if self.entity is not None:
                raise SpawnRefused("OPERATION_FAILED", f"this sim holds one robot at a time "
                                   f"and has {self.entity.name!r}: delete it first")
            self.entity = Entity(name, namespace, kind, model, position)
            return self.entity

    def _name_for(self, name: str, own_name: str, allow_renaming: bool) -> str:
        taken = self.entity.name if self.entity is not None else None
        if name and not NAME_PATTERN.match(name):
            if not allow_renaming:
                raise SpawnRefused("NAME_INVALID", f"name: {name!r} is not a name (a letter, "
                                   "then letters, digits, underscores)")
            name = ""
        if not name:
            if not allow_renaming:
                raise SpawnRefused("NAME_INVALID", "name: empty, and allow_renaming is false")
            name = own_name if NAME_PATTERN.match(own_name or "") else "robot"
        if name == taken:
            if not allow_renaming:
                raise SpawnRefused("NAME_NOT_UNIQUE", f"name: {name!r} is taken")
            name = f"{name}_2"
        return name

    def delete(self, name: str) -> None:
        with self.lock:
            self.find(name, links=False)
            self.entity = None

    def find(self, name: str, links: bool = True) -> tuple[Entity, str]:
        """The entity and link a name means: NAME (its root link, leg), NAME/leg, NAME/body;
        NAME alone where `links` is false."""
        with self.lock:
            entity = self.entity
        base, _, link = name.partition("/")
        if entity is None or base != entity.name or (link and not links) or (
                link and link not in entity.links):
            known = [] if entity is None else [entity.name] + [
                f"{entity.name}/{n}" for n in entity.links] * links
            raise WorldError("NOT_FOUND", f"entity: no {name!r}; there are "
                             + (", ".join(known) if known else "none (spawn one)"))
        return entity, link or "leg"

    def names(self, pattern: str) -> list[str]:
        """The entities whose name the regular expression finds (all where it is empty)."""
        try:
            found = re.compile(pattern)
        except re.error as error:
            raise WorldError("OPERATION_FAILED", f"filters.filter: {pattern!r} is not a "
                             f"regular expression: {error}") from None
        with self.lock:
            names = [self.entity.name] if self.entity is not None else []
        return [n for n in names if found.search(n)]

    def reset(self, scope: int) -> None:
        """ResetSimulation's scope: the time to 0, the robot to its spawn state, the spawned
        robot removed (0 and 255: all three)."""
        if scope in (0, SCOPE_ALL):
            scope = SCOPE_TIME | SCOPE_STATE | SCOPE_SPAWNED
        if not scope & (SCOPE_TIME | SCOPE_STATE | SCOPE_SPAWNED):
            raise WorldError("FEATURE_UNSUPPORTED", f"scope: {scope} has none of the bits "
                             "TIME 1, STATE 2, SPAWNED 4")
        with self.lock:
            if scope & SCOPE_TIME:
                self.time = 0.0
            if scope & SCOPE_SPAWNED:
                self.entity = None
            elif scope & SCOPE_STATE and self.entity is not None:
                self.entity.reset()

    def advance(self, steps: int) -> None:
        """`steps` physics steps of the robot, the world's time with them."""
        with self.lock:
            if self.entity is None:
                raise WorldError("OPERATION_FAILED", "steps: no robot to step; spawn one")
            self.entity.step(steps)
            self.time += steps * self.entity.timestep


def _checked_pose(position: tuple, orientation: tuple, frame: str) -> tuple:
    """The spawn position, where the pose is one the robot can stand in."""
    if frame not in ("", "world"):
        raise SpawnRefused("INVALID_POSE", f"initial_pose.header.frame_id: {frame!r} is not "
                           "a frame of this sim; it knows 'world'")
    values = list(position) + list(orientation)
    if not all(math.isfinite(v) for v in values):
        raise SpawnRefused("INVALID_POSE", "initial_pose: not finite")
    w, x, y, z = orientation
    if abs(abs(w) - 1.0) > UPRIGHT_TOLERANCE or max(abs(x), abs(y), abs(z)) > math.sqrt(
            UPRIGHT_TOLERANCE):
        raise SpawnRefused("INVALID_POSE", f"initial_pose.pose.orientation: (w, x, y, z) = "
                           f"{tuple(orientation)}; the robot's joints are vertical slides, it "
                           "stands upright only (w = 1)")
    if position[2] < 0.0:
        raise SpawnRefused("INVALID_POSE", f"initial_pose.pose.position.z: {position[2]!r} m "
                           "puts the foot below the ground")
    return tuple(float(p) for p in position)
