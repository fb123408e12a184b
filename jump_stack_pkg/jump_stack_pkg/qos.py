"""Named QoS profiles of the jump stack, shared by every node and client."""

from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)


def _reliable(depth: int, durability: DurabilityPolicy) -> QoSProfile:
    """Reliable, keep-last `depth`: the stack's every profile but the sensor streams'."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE, durability=durability)


# The last design: a monitor or sim that starts late still receives it.
LATCHED_DESIGN = _reliable(1, DurabilityPolicy.TRANSIENT_LOCAL)

# The designs of a sweep's rows, on the same topic: they come as fast as rows finish (a few
# milliseconds apart), faster than a reader takes each; a writer keeping only the last
# replaces one that a reliable reader has not had yet. Kept as the rows' results are. A
# reader of LATCHED_DESIGN still matches, and receives the last.
KEPT_DESIGNS = _reliable(50, DurabilityPolicy.TRANSIENT_LOCAL)

# Diagnostics: every one matters, none may be dropped.
RELIABLE_EVENTS = _reliable(50, DurabilityPolicy.VOLATILE)

# Results: reliable, and the last ones kept (transient local). A result can go out within
# milliseconds of a goal (a diverging run, a refused one), before the sim node's writer has
# matched a monitor that the client already sees; kept, it still reaches that monitor, and a
# monitor that starts late judges the kept results of the runs it missed.
KEPT_RESULTS = _reliable(50, DurabilityPolicy.TRANSIENT_LOCAL)

# Phase events: reliable, and the last ones kept (transient local) so that a monitor that
# matches the sim node late, after a run began, still learns that the run is under way.
PHASE_EVENTS = _reliable(50, DurabilityPolicy.TRANSIENT_LOCAL)

# Trajectories, one message a run with every sample of it: reliable, so that none is lost, and
# the last ones kept (transient local) for a subscriber that comes after its run. Each holds
# some 3000 samples of 10 floats at 1 m: 32 of them are a few MB.
KEPT_TRAJECTORIES = _reliable(32, DurabilityPolicy.TRANSIENT_LOCAL)

# Verdicts: reliable, and kept (transient local) so that a client whose subscription is matched
# only after the verdict went out, or that asks later, still receives it.
KEPT_VERDICTS = _reliable(100, DurabilityPolicy.TRANSIENT_LOCAL)

# The goal, result and cancel services of the stack's actions. rclpy's default for services
# keeps 10 requests, fewer than a script sends at once (a burst beyond them is dropped by the
# server, or their answers at the client). Each side keeps this many instead, the bound on
# the requests of one kind that may be in flight at once.
MAX_REQUESTS_IN_FLIGHT = 1000
ACTION_REQUESTS = _reliable(MAX_REQUESTS_IN_FLIGHT, DurabilityPolicy.VOLATILE)

# High-rate state streams (JumpState, /clock): the newest sample is what counts.
SENSOR_STATE = qos_profile_sensor_data

# /joint_states: reliable, as joint_state_broadcaster and joint_state_publisher publish it, so
# that a subscriber with default QoS (reliable) receives it, and a best-effort one too; with
# room for a burst of an unpaced run (100 messages: a second of sim time at the default
# 100 Hz, which an unpaced run publishes within some 30 ms).
JOINT_STATES = _reliable(100, DurabilityPolicy.VOLATILE)

# Markers of the robot for RViz and Foxglove: reliable, as their displays subscribe by default
# (a best-effort publisher would match none of them), with room for a burst of an unpaced run.
MARKERS = _reliable(100, DurabilityPolicy.VOLATILE)

# An outside controller's stroke commands: reliable, as ros2_control's effort controllers
# subscribe to theirs (a best-effort publisher would match none of them), keep-last 10. In
# lockstep one is in flight at a time; without it the newest is what counts.
STROKE_COMMANDS = _reliable(10, DurabilityPolicy.VOLATILE)
