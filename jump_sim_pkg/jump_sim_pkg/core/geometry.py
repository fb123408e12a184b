"""The robot's shapes: the sizes it is drawn with (the sim's model, the markers, the
renderings, the URDF) and the principal inertias of its two rigid bodies, the same in the MJCF
and the URDF. Pure Python."""

from __future__ import annotations

# Radius of the foot sphere and size of the drawn body, in leg lengths (geometry only).
FOOT_RADIUS = 0.02  # [l]
BODY_HALF_SIZE = 0.08  # [l]
# The body's box, its half sizes in BODY_HALF_SIZE (x, y, z) [-].
BODY_BOX = (1.5, 1.5, 1.0)  # [BODY_HALF_SIZE l]
# Smallest principal inertia a body is given [kg m^2]: a 1 cm leg's own izz (about 1e-22) is
# below what MuJoCo takes (mjMINVAL, 1e-15). Slide joints never use the inertias.
MIN_INERTIA = 1e-14  # [kg m^2]
# The column is drawn at least this thick, to be seen in a filmstrip frame (geometry only).
COLUMN_DRAWN_RADIUS = 0.025  # [l]


def drawn_column_radius(leg_radius: float, leg_length: float) -> float:
    """The column's radius as drawn (the sim's model, the markers): its own, or at least
    COLUMN_DRAWN_RADIUS leg lengths [in the unit of both]."""
    return max(leg_radius, COLUMN_DRAWN_RADIUS * leg_length)


def principal_inertias(leg_mass: float, body_mass: float, leg_length: float,
                       leg_diameter: float) -> dict[str, tuple[float, float, float]]:
    """The leg's and the body's principal inertias about their centres of mass [kg m^2] (SI
    masses and lengths): the leg a solid cylinder (d, l), the body its drawn box (BODY_BOX);
    each at least MIN_INERTIA. Slide joints never use them; they make the MJCF and the URDF
    the same rigid bodies."""
    l, r = leg_length, 0.5 * leg_diameter
    across = leg_mass * (3.0 * r ** 2 + l ** 2) / 12.0
    along = leg_mass * r ** 2 / 2.0
    a, b, c = (2.0 * half * BODY_HALF_SIZE * l for half in BODY_BOX)  # the box's edges [m]
    box = [body_mass * (b ** 2 + c ** 2) / 12.0, body_mass * (a ** 2 + c ** 2) / 12.0,
           body_mass * (a ** 2 + b ** 2) / 12.0]
    return {"leg": tuple(max(MIN_INERTIA, i) for i in (across, across, along)),
            "body": tuple(max(MIN_INERTIA, i) for i in box)}
