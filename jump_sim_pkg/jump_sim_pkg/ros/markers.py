"""The robot drawn for RViz and Foxglove: a visualization_msgs/MarkerArray of the leg and the
body in frame `world` from a state sample, so that a 3D panel shows the jump with no TF and no
robot_state_publisher. The shapes are those of the sim's model (robot.py); SI units."""

from __future__ import annotations

from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from jump_sim_pkg.core.outcome import Sample
from jump_sim_pkg.core.geometry import BODY_HALF_SIZE, drawn_column_radius
from jump_sim_pkg.core.robot import RobotSpec

FRAME = "world"
NAMESPACE = "jump_robot"
# A marker outlives a paused stream by this much before RViz drops it [s]: a stack between
# jumps shows no stale robot for long.
LIFETIME = 1.0  # [s]
LEG_COLOR = ColorRGBA(r=0.35, g=0.6, b=1.0, a=1.0)  # as robot.py draws the column
BODY_COLOR = ColorRGBA(r=0.85, g=0.35, b=0.2, a=1.0)  # and the body


class RobotMarkers:
    """Markers of one robot: `update(sample, stamp)` gives its MarkerArray at that sample."""

    def __init__(self, robot: RobotSpec) -> None:
        l = robot.leg_length
        drawn = 2.0 * drawn_column_radius(0.5 * robot.leg_diameter, l)
        box = BODY_HALF_SIZE * l
        self.leg_length = l
        self._leg = self._marker(0, Marker.CYLINDER, Vector3(x=drawn, y=drawn, z=l), LEG_COLOR)
        self._body = self._marker(1, Marker.CUBE, Vector3(x=3.0 * box, y=3.0 * box, z=2.0 * box),
                                  BODY_COLOR)
        self._array = MarkerArray(markers=[self._leg, self._body])

    @staticmethod
    def _marker(marker_id: int, shape: int, scale: Vector3, color: ColorRGBA) -> Marker:
        return Marker(header=Header(frame_id=FRAME), ns=NAMESPACE, id=marker_id, type=shape,
                      action=Marker.ADD, scale=scale, color=color,
                      pose=Pose(position=Point(), orientation=Quaternion(w=1.0)),
                      lifetime=Duration(sec=int(LIFETIME), nanosec=0))

    def update(self, sample: Sample, stamp: Time) -> MarkerArray:
        """The array at this sample (the same message objects, refilled): the column's centre
        half a leg above the foot, the body's box at its centre of mass."""
        self._leg.header.stamp = self._body.header.stamp = stamp
        self._leg.pose.position.z = sample.leg_height + 0.5 * self.leg_length
        self._body.pose.position.z = sample.body_height
        return self._array
