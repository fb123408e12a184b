"""Named QoS profiles of the jump stack, shared by every node and client."""

from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)

# The last design: a monitor or sim that starts late still receives it.
LATCHED_DESIGN = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                            reliability=ReliabilityPolicy.RELIABLE,
                            durability=DurabilityPolicy.TRANSIENT_LOCAL)

# Results, verdicts and phase events: every one matters, none may be dropped.
RELIABLE_EVENTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE)

# Phase events: reliable, and the last ones kept (transient local) so that a monitor that
# matches the sim node late, after a run began, still learns that the run is under way.
PHASE_EVENTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)

# Verdicts: reliable, and kept (transient local) so that a client whose subscription is matched
# only after the verdict went out, or that asks later, still receives it.
KEPT_VERDICTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                           reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)

# High-rate state streams (JumpState, JointState): the newest sample is what counts.
SENSOR_STATE = qos_profile_sensor_data
