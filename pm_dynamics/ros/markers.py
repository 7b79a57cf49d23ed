"""RViz view of the mechanism: ~/markers (visualization_msgs/MarkerArray), in base_frame, at markers_rate.

Three markers (namespace pm_dynamics): 'limbs', a LINE_LIST with every limb a line from its base point a_i to its
platform point b_i = p + R b_i^m at the last tick's pose, coloured by its force against its force limit (the limit
on the force's side, limbs.<name>.force_limits) or, without one, against the largest |F| of any limb so far: green
at 0, yellow at half, red at the limit; 'platform', a closed LINE_STRIP through the platform points (ordered around
their centroid in the platform's xy-plane); 'base', the same through the base points. Published from a timer of its
own (never from the ticks) while the ticks publish efforts; each marker lives three periods, so the view clears when
the node stops. Messages allocated once and refilled.
"""

import math

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

NAMESPACE = 'pm_dynamics'
OUTLINE_COLOR = (0.6, 0.6, 0.65, 1.0)


def outline_order(points):
    """Indices of the distinct points (3-tuples) ordered by their angle about their centroid in the xy-plane."""
    distinct = []
    for i, p in enumerate(points):
        if all(max(abs(a - b) for a, b in zip(p, points[j])) > 1e-9 for j in distinct):
            distinct.append(i)
    cx = sum(points[i][0] for i in distinct) / len(distinct)
    cy = sum(points[i][1] for i in distinct) / len(distinct)
    return sorted(distinct, key=lambda i: math.atan2(points[i][1] - cy, points[i][0] - cx))


def force_ratio(force, limits, largest):
    """|F| relative to the limit on its side ((min, max) or None: the largest |F| so far), in [0, 1]."""
    if limits is not None:
        bound = limits[1] if force >= 0.0 else -limits[0]
        if bound > 0.0:
            return min(abs(force) / bound, 1.0)
    return min(abs(force) / largest, 1.0) if largest > 0.0 else 0.0


def ratio_color(ratio):
    """(r, g, b) from green (0) through yellow (0.5) to red (1)."""
    return min(2.0 * ratio, 1.0), min(2.0 * (1.0 - ratio), 1.0), 0.0


def rotate(q, v):
    """R(q) v for a unit quaternion xyzw (3-tuple): v + 2 w (u x v) + 2 u x (u x v)."""
    x, y, z, w = q
    cx, cy, cz = y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0]
    return (v[0] + 2.0 * (w * cx + y * cz - z * cy), v[1] + 2.0 * (w * cy + z * cx - x * cz),
            v[2] + 2.0 * (w * cz + x * cy - y * cx))


def _marker(kind, marker_id, frame, width, lifetime_s, count):
    marker = Marker(type=kind, id=marker_id, ns=NAMESPACE, action=Marker.ADD)
    marker.header.frame_id = frame
    marker.pose.orientation.w = 1.0
    marker.scale.x = width
    marker.lifetime = Duration(sec=int(lifetime_s), nanosec=int(lifetime_s % 1.0 * 1e9))
    marker.points = [Point() for _ in range(count)]
    return marker


class MechanismMarkers:
    """The MarkerArray of `node`'s mechanism (manipulator, base_frame), refilled from tick.last_sample by
    `publish`."""

    def __init__(self, node, publisher, tick, rate_hz):
        self.publisher, self.tick = publisher, tick
        limbs = node.manipulator.mechanism.limbs
        self.base = [tuple(limb.base_point.tolist()) for limb in limbs]
        self.platform = [tuple(limb.platform_point.tolist()) for limb in limbs]
        self.limits = [limb.force_limits for limb in limbs]
        self.largest = 0.0
        size = max(math.sqrt(sum(c * c for c in p)) for p in self.base + self.platform) or 1.0
        lifetime = 3.0 / rate_hz
        self.limbs = _marker(Marker.LINE_LIST, 0, node.base_frame, 0.02 * size, lifetime, 2 * len(limbs))
        self.limbs.colors = [ColorRGBA(a=1.0) for _ in range(2 * len(limbs))]
        self.platform_order = outline_order(self.platform)
        self.outline = _marker(Marker.LINE_STRIP, 1, node.base_frame, 0.01 * size, lifetime,
                               len(self.platform_order) + 1)
        base_order = outline_order(self.base)
        base = _marker(Marker.LINE_STRIP, 2, node.base_frame, 0.01 * size, lifetime, len(base_order) + 1)
        for marker in (self.outline, base):
            marker.color.r, marker.color.g, marker.color.b, marker.color.a = OUTLINE_COLOR
        for point, i in zip(base.points, base_order + base_order[:1]):
            point.x, point.y, point.z = self.base[i]
        for point, a in zip(self.limbs.points[0::2], self.base):
            point.x, point.y, point.z = a
        self.markers = [self.limbs, self.outline, base]
        self.message = MarkerArray(markers=self.markers)
        self.published = 0

    def publish(self):
        """The markers of the last tick's pose and forces (nothing before the first efforts)."""
        pose, result = self.tick.last_sample
        if pose is None or result is None:
            return
        position, quaternion = pose
        ends = [tuple(p + r for p, r in zip(position, rotate(quaternion, b))) for b in self.platform]
        forces = result.forces.tolist()
        self.largest = max(self.largest, max(abs(f) for f in forces))
        for k, (end, force, limits) in enumerate(zip(ends, forces, self.limits)):
            self.limbs.points[2 * k + 1].x, self.limbs.points[2 * k + 1].y, self.limbs.points[2 * k + 1].z = end
            r, g, b = ratio_color(force_ratio(force, limits, self.largest))
            for color in self.limbs.colors[2 * k:2 * k + 2]:
                color.r, color.g, color.b = r, g, b
        for point, i in zip(self.outline.points, self.platform_order + self.platform_order[:1]):
            point.x, point.y, point.z = ends[i]
        sec, nanosec = divmod(self.tick.stamp_ns, 1_000_000_000)      # the last efforts' stamp
        for marker in self.markers:
            marker.header.stamp.sec, marker.header.stamp.nanosec = sec, nanosec
        self.publisher.publish(self.message)
        self.published += 1
