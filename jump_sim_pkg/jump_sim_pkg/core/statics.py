"""The robot at rest where its contacts carry it, found rather than simulated: Newton's method
on MuJoCo's own forward dynamics (JumpSimulation.place). Each soft constraint here (the ground
contact, the stroke's lower stop) has a constant impedance (robot.solimp_of), so its force is
linear in its depth and the second iteration lands on the rest. No ROS."""

from __future__ import annotations

import math

from jump_sim_pkg.core.simulation import Diverged, JumpSimulation

# At most this many Newton iterations; each derivative from its coordinate pressed REST_PROBE
# deeper into its constraint; at rest when the accelerations are below REST_TOLERANCE.
REST_ITERATIONS = 6  # [-]
REST_PROBE = 1e-7  # [l]
REST_TOLERANCE = 1e-9  # [g]


def stand(sim: JumpSimulation) -> None:
    """Stand the robot still where its weight is carried: leg_z and stroke where, at no speed,
    the ground contact and the stroke's lower stop hold leg and body with no acceleration.
    That is where a simulation of the standing robot settles to (to ~1e-13 l after 60 contact
    time constants, hundreds of steps), in a few forward calls. Diverged if REST_ITERATIONS
    do not find it."""
    q = [sim.leg_height(), sim.stroke()]
    for _ in range(REST_ITERATIONS):
        accel = sim.place(*q)
        if max(abs(accel[0]), abs(accel[1])) < REST_TOLERANCE:
            return
        # the Jacobian's columns d accel / d q_k, by a probe deeper into the constraints
        columns = []
        for k in range(2):
            deeper = list(q)
            deeper[k] -= REST_PROBE
            columns.append([(a - b) / REST_PROBE for a, b in zip(accel, sim.place(*deeper))])
        (j00, j10), (j01, j11) = columns
        det = j00 * j11 - j01 * j10
        if not (math.isfinite(det) and det != 0.0):
            break
        q = [q[0] + (j01 * accel[1] - j11 * accel[0]) / det,
             q[1] + (j10 * accel[0] - j00 * accel[1]) / det]
    raise Diverged("the standing robot found no rest on its contacts")


def ease_leg(sim: JumpSimulation) -> None:
    """Place the leg, at no speed, where the ground carries what presses on it now (the body
    moving as it does): the contact of a leg held while the load on it changed, eased to that
    load. Where REST_ITERATIONS do not find it, the leg stays where it is."""
    start = z = sim.leg_height()
    for _ in range(REST_ITERATIONS):
        accel = sim.place(z)[0]
        if abs(accel) < REST_TOLERANCE:
            return
        slope = (accel - sim.place(z - REST_PROBE)[0]) / REST_PROBE
        if not (math.isfinite(slope) and slope != 0.0):
            break
        z -= accel / slope
    sim.place(start)
