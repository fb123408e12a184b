"""What a world's robot is spawned from (world.py): a resource, read and built into the SI
MuJoCo model that the world steps. Three formats: a design as JSON (`jumpctl design --json`),
a URDF as `jumpctl export` writes it (its <jump_physics> element says what URDF cannot: the
leg's axial stiffness, gravity, the foot, the motor), or an MJCF, stepped as it is written. A
refusal is a SpawnRefused whose code is the standard's (SpawnEntity's) name for it. Pure
MuJoCo and Python, no ROS."""

from __future__ import annotations

import json
import math
import os
import urllib.parse
from typing import Optional
from xml.etree import ElementTree

import mujoco

from jump_design_pkg import quantities
from jump_design_pkg.motor import Refused as MotorRefused
from jump_design_pkg.motor import motor_of
from jump_sim_pkg.core.robot import RobotSpec

# The formats SpawnEntity takes, as SimulatorFeatures.spawn_formats names them.
FORMATS = ("urdf", "mjcf", "json")
# What a jumping robot's MJCF must have for the world to step and command it.
JOINTS = ("leg_z", "stroke")
ACTUATOR = "push"
# A resource file larger than this is refused before it is read [bytes].
MAX_RESOURCE_BYTES = 16 * 1024 * 1024  # [bytes]
# The design JSON's keys, by the RobotSpec field each fills.
_JSON_KEYS = {"leg_length": "l", "stroke": "l_acc", "leg_diameter": "d", "body_mass": "m_b",
              "leg_mass": "m_l", "force": "F", "axial_stiffness": "k_leg", "gravity": "g"}
# The URDF's <jump_physics> attributes: RobotSpec fields the links and joints do not carry.
PHYSICS_FIELDS = ("axial_stiffness", "gravity", "foot_stiffness", "foot_damping_ratio",
                  "motor_stall_force", "motor_speed_slope", "motor_armature")


class SpawnRefused(ValueError):
    """A spawn refused: `code` is the standard's name for why (NO_RESOURCE, NOT_FOUND,
    UNSUPPORTED_FORMAT, RESOURCE_PARSE_ERROR, NAME_INVALID, NAME_NOT_UNIQUE, NAMESPACE_INVALID,
    INVALID_POSE, OPERATION_FAILED), the message names the field and the reason."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code


def read(uri: str, text: str) -> tuple[str, str]:
    """The resource's format and text: the file at `uri` (a path, or a file:// URI) where it
    is given, else `text` itself; its format by the file's extension, else by its content."""
    if not uri:
        if not text.strip():
            raise SpawnRefused("NO_RESOURCE", "entity_resource: both uri and resource_string "
                                              "are empty")
        return _format_of(text, ""), text
    parsed = urllib.parse.urlparse(uri)
    if parsed.scheme not in ("", "file"):
        raise SpawnRefused("UNSUPPORTED_FORMAT", f"entity_resource.uri: {uri!r}: only a file "
                           f"path or a file:// URI is read (not {parsed.scheme}://)")
    path = urllib.parse.unquote(parsed.path) if parsed.scheme else uri
    try:
        if os.path.getsize(path) > MAX_RESOURCE_BYTES:
            raise SpawnRefused("RESOURCE_PARSE_ERROR", f"entity_resource.uri: {path} is over "
                               f"{MAX_RESOURCE_BYTES} bytes, more than a robot's file")
        with open(path, encoding="utf-8") as file:
            content = file.read()
    except (OSError, UnicodeDecodeError) as error:
        raise SpawnRefused("NOT_FOUND", f"entity_resource.uri: cannot read {path}: "
                           f"{error}") from None
    return _format_of(content, os.path.splitext(path)[1].lower()), content


def _format_of(text: str, extension: str) -> str:
    """urdf, mjcf or json: by the extension where it says, else by the content."""
    by_extension = {".urdf": "urdf", ".json": "json", ".mjcf": "mjcf", ".xml": None}
    if by_extension.get(extension):
        return by_extension[extension]
    stripped = text.lstrip()
    if stripped.startswith(("{", "[")):
        return "json"
    if stripped.startswith("<"):
        try:
            tag = ElementTree.fromstring(text).tag
        except ElementTree.ParseError as error:
            raise SpawnRefused("RESOURCE_PARSE_ERROR", f"entity_resource: not well-formed "
                                                       f"XML: {error}") from None
        if tag in ("robot", "mujoco"):
            return "urdf" if tag == "robot" else "mjcf"
        raise SpawnRefused("UNSUPPORTED_FORMAT", f"entity_resource: XML of <{tag}>, neither "
                                                 "a URDF <robot> nor an MJCF <mujoco>")
    raise SpawnRefused("UNSUPPORTED_FORMAT", "entity_resource: neither JSON nor XML; the "
                                             f"formats taken: {', '.join(FORMATS)}")


def build(kind: str, text: str, timestep_of) -> tuple[mujoco.MjModel, str]:
    """The resource's MuJoCo model in SI units and the name it gives itself. `timestep_of`
    gives a RobotSpec's model (export.si_model) for the formats that describe a robot."""
    if kind == "mjcf":
        try:
            model = mujoco.MjModel.from_xml_string(text)
        except ValueError as error:
            raise SpawnRefused("RESOURCE_PARSE_ERROR", f"mjcf: MuJoCo refused it: "
                               f"{' '.join(str(error).split())}") from None
        check_jumper(model)
        return model, _model_name(text)
    robot, name = robot_of_json(text) if kind == "json" else robot_of_urdf(text)
    try:
        return timestep_of(robot), name
    except (ValueError, ArithmeticError) as error:  # the timestep policy, MuJoCo's compiler
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"{kind}: {error}") from None


def check_jumper(model: mujoco.MjModel) -> None:
    """Refuse a model without the joints and the actuator the world reads and commands."""
    for kind, names in ((mujoco.mjtObj.mjOBJ_JOINT, JOINTS),
                        (mujoco.mjtObj.mjOBJ_ACTUATOR, (ACTUATOR,))):
        for name in names:
            if mujoco.mj_name2id(model, kind, name) < 0:
                raise SpawnRefused("RESOURCE_PARSE_ERROR", f"mjcf: no {name!r}; a jumping "
                                   f"robot has the joints {' and '.join(JOINTS)} and the "
                                   f"actuator {ACTUATOR} (as jumpctl export writes it)")


def _model_name(text: str) -> str:
    return ElementTree.fromstring(text).get("model", "")


def robot_of_json(text: str) -> tuple[RobotSpec, str]:
    """A design's JSON object (`jumpctl design --json`) as the robot it describes, with its
    motor where it has one; the name: "design_" and its id."""
    try:
        report = json.loads(text)
    except ValueError as error:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"json: {error}") from None
    if not isinstance(report, dict):
        raise SpawnRefused("RESOURCE_PARSE_ERROR", "json: a design is one JSON object")
    values = {}
    for field, key in _JSON_KEYS.items():
        values[field] = _number(report, key, "json")
    foot = {"foot_stiffness": _number(report, "k_foot", "json", 0.0),
            "foot_damping_ratio": _number(report, "zeta_foot", "json", 1.0) or 1.0}
    robot = _checked(RobotSpec(**values, **foot), "json")
    motor = report.get("motor")
    if motor is not None:
        try:
            entry = {q.key: motor[q.key] for q in quantities.MOTOR if q.key in motor}
            robot = robot.driven_by(motor_of(entry, str(motor.get("name", ""))),
                                    _number(motor, "ratio", "json: motor"))
        except (MotorRefused, TypeError, AttributeError) as error:
            raise SpawnRefused("RESOURCE_PARSE_ERROR", f"json: motor: {error}") from None
        robot = _checked(robot, "json: motor")
    return robot, f"design_{report.get('design_id', '')}".rstrip("_")


def robot_of_urdf(text: str) -> tuple[RobotSpec, str]:
    """A URDF as `jumpctl export` writes it as the robot it describes: the links leg (its
    mass, its cylinder) and body (its mass), the joint stroke (its travel, its effort), and
    <jump_physics> for the rest; the name: the robot's."""
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as error:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"urdf: not well-formed XML: "
                                                   f"{error}") from None
    physics = root.find("jump_physics")
    if physics is None:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", "urdf: no <jump_physics> element (the "
                           "leg's axial stiffness, gravity, foot and motor, which URDF has no "
                           "words for; jumpctl export writes it)")
    values = {field: _number(physics.attrib, field, "urdf: jump_physics", 0.0)
              for field in PHYSICS_FIELDS}
    cylinder = root.find("link[@name='leg']/collision/geometry/cylinder")
    limit = root.find("joint[@name='stroke']/limit")
    if cylinder is None or limit is None:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", "urdf: no link 'leg' with a cylinder or "
                           "no joint 'stroke' with a limit")
    values.update(
        leg_length=_number(cylinder.attrib, "length", "urdf: leg's cylinder"),
        leg_diameter=2.0 * _number(cylinder.attrib, "radius", "urdf: leg's cylinder"),
        stroke=_number(limit.attrib, "upper", "urdf: stroke's limit"),
        force=_number(limit.attrib, "effort", "urdf: stroke's limit"),
        leg_mass=_mass(root, "leg"), body_mass=_mass(root, "body"))
    return _checked(RobotSpec(**values), "urdf"), root.get("name", "")


def _mass(root: ElementTree.Element, link: str) -> float:
    mass = root.find(f"link[@name='{link}']/inertial/mass")
    if mass is None:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"urdf: link {link!r} has no mass")
    return _number(mass.attrib, "value", f"urdf: {link}'s mass")


def _number(mapping, key: str, where: str, default: Optional[float] = None) -> float:
    """mapping[key] as a finite float; SpawnRefused naming where and the key otherwise."""
    if key not in mapping and default is None:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"{where}: no {key!r}")
    try:
        value = float(mapping.get(key, default))
    except (TypeError, ValueError):
        value = math.nan
    if not math.isfinite(value):
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"{where}: {key} must be a finite number, "
                           f"got {mapping.get(key)!r}")
    return value


def _checked(robot: RobotSpec, where: str) -> RobotSpec:
    try:
        robot.check()
    except ValueError as error:
        raise SpawnRefused("RESOURCE_PARSE_ERROR", f"{where}: {error}") from None
    return robot
