"""ROS 2 messages <-> numpy arrays in models.md conventions (SI, base frame, twist [v, omega], quaternion xyzw).

Every function that reads a message raises ValueError saying what in it cannot be used.
"""

import numpy as np
from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import Quaternion, Transform, Twist, Vector3
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint


def time_ns(stamp):
    """builtin_interfaces Time or Duration -> integer nanoseconds."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def stamp(nanoseconds):
    """Integer nanoseconds -> builtin_interfaces Time."""
    sec, nanosec = divmod(int(nanoseconds), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def duration(seconds):
    """Seconds -> builtin_interfaces Duration (rounded to the nanosecond)."""
    sec, nanosec = divmod(int(round(seconds * 1e9)), 1_000_000_000)
    return Duration(sec=sec, nanosec=nanosec)


def _vector(v):
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _twist_msg(v):
    return Twist(linear=_vector(v[:3]), angular=_vector(v[3:]))


def trajectory_message(times, position, quaternion, twist=None, accel=None, stamp_ns=0, frame_id='base',
                       joint='platform'):
    """MultiDOFJointTrajectory of the platform joint: times (K,) s from the start stamp_ns (0: on receipt),
    position (K, 3), quaternion (K, 4) xyzw, optional twist and accel (K, 6), models.md conventions."""
    msg = MultiDOFJointTrajectory(header=Header(stamp=stamp(stamp_ns), frame_id=frame_id), joint_names=[joint])
    for k, t in enumerate(times):
        (x, y, z, w), point = quaternion[k], MultiDOFJointTrajectoryPoint(time_from_start=duration(t))
        point.transforms = [Transform(translation=_vector(position[k]),
                                      rotation=Quaternion(x=float(x), y=float(y), z=float(z), w=float(w)))]
        if twist is not None:
            point.velocities = [_twist_msg(twist[k])]
        if accel is not None:
            point.accelerations = [_twist_msg(accel[k])]
        msg.points.append(point)
    return msg


def _twist(msg):
    return [msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z]


def _check_frame(frame_id, base_frame):
    # An empty frame_id is taken as base_frame (many publishers leave it empty); any other frame is refused,
    # since the node does no transforms.
    if frame_id not in ('', base_frame):
        raise ValueError(f'header.frame_id is {frame_id!r}, expected {base_frame!r} (base_frame); '
                         'the node does not transform between frames')


def trajectory_points(msg, joint, base_frame):
    """MultiDOFJointTrajectory of one joint (the platform) -> (times (K,) s, position (K, 3), quaternion (K, 4),
    twist (K, 6) or None, accel (K, 6) or None), times from the message's start (time_from_start).

    Every point must carry the same kinds of data: all of them velocities (or none), all accelerations (or none).
    """
    _check_frame(msg.header.frame_id, base_frame)
    if list(msg.joint_names) != [joint]:
        raise ValueError(f'joint_names is {list(msg.joint_names)}, expected [{joint!r}] (one joint: the platform, '
                         'parameter platform_joint)')
    points = msg.points
    if not points:
        raise ValueError('the trajectory has no points')
    carried = {field: len(getattr(points[0], field)) for field in ('velocities', 'accelerations')}
    for k, point in enumerate(points):
        if len(point.transforms) != 1:
            raise ValueError(f'point {k}: {len(point.transforms)} transforms, expected 1 (one joint)')
        for field, count in carried.items():
            if len(getattr(point, field)) not in (0, 1):
                raise ValueError(f'point {k}: {len(getattr(point, field))} {field}, expected 0 or 1 (one joint)')
            if len(getattr(point, field)) != count:
                raise ValueError(f'point {k} has {len(getattr(point, field))} {field}, point 0 has {count}: every '
                                 'point must carry the same kinds of data')
    times = np.array([time_ns(point.time_from_start) * 1e-9 for point in points])
    transforms = [point.transforms[0] for point in points]
    position = np.array([[t.translation.x, t.translation.y, t.translation.z] for t in transforms])
    quaternion = np.array([[t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w] for t in transforms])
    twist = np.array([_twist(point.velocities[0]) for point in points]) if carried['velocities'] else None
    accel = np.array([_twist(point.accelerations[0]) for point in points]) if carried['accelerations'] else None
    return times, position, quaternion, twist, accel


def wrench(msg, base_frame):
    """WrenchStamped -> [F, T] (6,) at the platform origin, base frame."""
    _check_frame(msg.header.frame_id, base_frame)
    w = msg.wrench
    value = np.array([w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z])
    if not np.all(np.isfinite(value)):
        raise ValueError(f'the wrench is not finite: {value.tolist()}')
    return value


def joint_state(names, nanoseconds, lengths, velocities, forces):
    """JointState of the actuators: position = lengths (m), velocity = length rates (m/s), effort = forces (N)."""
    return JointState(header=Header(stamp=stamp(nanoseconds)), name=list(names),
                      position=lengths.tolist(), velocity=velocities.tolist(), effort=forces.tolist())


def effort_command(forces):
    """Float64MultiArray of the forces in actuator order, as ros2_control's effort controllers take them."""
    msg = Float64MultiArray(data=forces.tolist())
    msg.layout.dim = [MultiArrayDimension(label='actuators', size=len(forces), stride=len(forces))]
    return msg
