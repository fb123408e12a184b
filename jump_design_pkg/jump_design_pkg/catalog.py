"""The motor catalog (motors.yaml, beside this module: real motors, each from a published
source it names) and motors read from a user's YAML file. Pure Python and PyYAML."""

from __future__ import annotations

import dataclasses
import functools
import pathlib

from jump_design_pkg.errors import Refused
from jump_design_pkg.motor import Motor, motor_of
from jump_design_pkg.plain_yaml import load_plain_yaml

CATALOG_FILE = pathlib.Path(__file__).with_name("motors.yaml")
# A motor file is a handful of lines; anything larger is not one (and is not parsed).
MOTOR_FILE_MAX_BYTES = 64 * 1024  # [B]


@dataclasses.dataclass(frozen=True)
class CatalogEntry:
    name: str
    maker: str
    model: str
    source: str
    motor: Motor


def _load_yaml(text: str, where: str):
    return load_plain_yaml(text, where, "a YAML mapping of a motor")


@functools.lru_cache(maxsize=1)
def catalog() -> dict[str, CatalogEntry]:
    """Every motor of the catalog by its name."""
    data = _load_yaml(CATALOG_FILE.read_text(encoding="utf-8"), str(CATALOG_FILE))
    out = {}
    for name, entry in data["motors"].items():
        out[name] = CatalogEntry(name=name, maker=entry["maker"], model=entry["model"],
                                 source=entry["source"],
                                 motor=motor_of(entry, name=name, field_prefix=f"motor {name}"))
    return out


def load_motor(spec: str, field: str = "motor") -> Motor:
    """The motor a user names: a catalog name, or the path of a YAML file holding one motor's
    mapping (motor.MOTOR_FIELDS). Refused naming `field` (or the file's key) and why."""
    entries = catalog()
    if spec in entries:
        return entries[spec].motor
    path = pathlib.Path(spec)
    if not path.is_file():
        raise Refused(field, f"{spec!r} is neither a motor of the catalog ("
                      + ", ".join(entries) + ") nor a YAML file")
    if path.stat().st_size > MOTOR_FILE_MAX_BYTES:
        raise Refused(field, f"{spec}: larger than {MOTOR_FILE_MAX_BYTES} bytes, not a motor file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise Refused(field, f"{spec}: cannot be read ({error})") from None
    data = _load_yaml(text, f"{field} {spec}")
    return motor_of(data, name=path.name, field_prefix=field)
