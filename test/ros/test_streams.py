"""Pose streams into pm_dynamics_node (its own process, real rclpy): ~/pose alone (twist and acceleration estimated,
compared with numpy's least-squares parabola over the same stamps), with ~/twist and ~/accel, held at rest after
setpoint_timeout, against trajectories (the latest message wins), refusals; and the rolling JointTrajectory of a
stream against Manipulator.solve. The Stewart platform (6-DOF: any twist is one it can make)."""

import re

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped, PoseStamped, TwistStamped
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, MultiDOFJointTrajectory

from pm_dynamics import Manipulator
from pm_dynamics.motion import paper_example
from pm_dynamics.motion.so3 import angular_rates, exp_so3, log_so3, matrix_to_quaternion, quaternion_to_matrix
from pm_dynamics.ros.conversions import stamp, time_ns, trajectory_message

from ros_helpers import (CONFIG, Client, diagnostic_values, efforts_array, node_process, params_file_for,
                         unique_domain_id)

WINDOW, TIMEOUT = 5, 0.3
TOLERANCE = 1e-8          # N: the node's fit and numpy's agree to rounding


@pytest.fixture(scope='module')
def stream(tmp_path_factory):
    params_file = params_file_for('arm', tmp_path_factory.mktemp('arm'))
    domain = unique_domain_id()
    # Reliable streams here, so that the node sees every pose this test sends (the default, best effort, may drop
    # one; the estimate would then still be right, but no longer the one computed here).
    args = ['-r', '__node:=arm', '-p', 'rate_hz:=200.0', '-p', f'stream_filter:={WINDOW}', '-p',
            'stamp_tolerance:=1.0', '-p', f'setpoint_timeout:={TIMEOUT}', '-p', 'diagnostics_period:=0.2', '-p',
            'joint_trajectory_topic:=/jtc/joint_trajectory'] + [
        arg for topic in ('pose', 'twist', 'accel')
        for arg in ('-p', f'qos_overrides./arm/{topic}.subscription.reliability:=reliable')]
    with node_process(domain, params_file=params_file, ros_args=args) as node, Client(domain) as client:
        client.node_process = node
        client.manipulator = Manipulator.from_yaml(params_file, node_name='arm')
        client.efforts = client.record(JointState, '/arm/efforts')
        client.joint_trajectories = client.record(JointTrajectory, '/jtc/joint_trajectory')
        client.diagnostics = client.record(DiagnosticArray, '/diagnostics')
        client.pubs = {'pose': client.node.create_publisher(PoseStamped, '/arm/pose', 10),
                       'twist': client.node.create_publisher(TwistStamped, '/arm/twist', 10),
                       'accel': client.node.create_publisher(AccelStamped, '/arm/accel', 10),
                       'trajectory': client.node.create_publisher(MultiDOFJointTrajectory, '/arm/trajectory', 10)}
        for publisher in client.pubs.values():
            client.spin_until(lambda: publisher.get_subscription_count() > 0, 15.0, publisher.topic_name)
        client.spin_until(lambda: client.diagnostics, 5.0, 'diagnostics')
        yield client
        assert node.stop() == 0, node.output()


def motion_samples(count, start_ns, seed=0):
    """`count` poses of a smooth motion around the hexapod's home, ~10 ms apart with jitter: (stamps ns, positions,
    quaternions)."""
    rng = np.random.default_rng(seed)
    stamps = start_ns + np.cumsum(rng.integers(7_000_000, 13_000_000, count))
    t = (stamps - stamps[0]) * 1e-9
    positions = np.stack([0.02 * np.sin(3.0 * t), 0.01 * np.cos(2.0 * t), 0.85 + 0.015 * np.sin(4.0 * t)], -1)
    rotation = exp_so3(np.stack([0.05 * np.sin(2.5 * t), -0.04 * np.sin(3.5 * t), 0.06 * t], -1))
    return stamps, positions, matrix_to_quaternion(rotation)


def pose_message(stamp_ns, position, quaternion, frame_id='base'):
    msg = PoseStamped()
    msg.header.stamp, msg.header.frame_id = stamp(stamp_ns), frame_id
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = map(float, position)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = map(float, quaternion)
    return msg


def rates_message(kind, value, frame_id='base', stamp_ns=0):
    msg = TwistStamped() if kind == 'twist' else AccelStamped()
    msg.header.frame_id, msg.header.stamp = frame_id, stamp(stamp_ns)
    part = getattr(msg, kind)
    part.linear.x, part.linear.y, part.linear.z, part.angular.x, part.angular.y, part.angular.z = map(float, value)
    return msg


def numpy_estimate(stamps, positions, quaternions, k):
    """Twist and acceleration at sample k from numpy's least-squares parabola through samples k - WINDOW + 1 .. k
    (positions and rotation vectors relative to sample k, times from its stamp)."""
    first = max(0, k - WINDOW + 1)
    tau = (stamps[first:k + 1] - stamps[k]) * 1e-9
    R = quaternion_to_matrix(quaternions[first:k + 1])
    y = np.concatenate([positions[first:k + 1], log_so3(R @ R[-1].T)], 1)
    degree = min(2, len(tau) - 1)
    if degree == 0:
        return np.zeros(6), np.zeros(6)
    coefficients = np.polyfit(tau, y, degree)[::-1]          # c0, c1[, c2]
    c0, c1 = coefficients[0], coefficients[1]
    c2 = coefficients[2] if degree == 2 else np.zeros(6)
    omega, epsilon = angular_rates(c0[3:], c1[3:], 2.0 * c2[3:])
    return np.concatenate([c1[:3], omega]), np.concatenate([2.0 * c2[:3], epsilon])


def send_stream(client, stamps, positions, quaternions, before=None):
    """Publish the poses (each `before(k)` first, if given), one every ~10 ms."""
    for k in range(len(stamps)):
        if before is not None:
            before(k)
        client.pubs['pose'].publish(pose_message(stamps[k], positions[k], quaternions[k]))
        client.spin_for(0.01)


def efforts_since(client, since_ns):
    return efforts_array([m for m in client.efforts if time_ns(m[1].header.stamp) > since_ns])


def matching(forces, expected):
    """For each row of forces, the index of the expected row it equals (to TOLERANCE), or -1."""
    distance = np.abs(forces[:, None, :] - expected[None, :, :]).max(-1)
    return np.where(distance.min(1) <= TOLERANCE, distance.argmin(1), -1)


def test_a_pose_stream_alone_gets_its_twist_and_acceleration_from_the_recent_poses(stream):
    stream.spin_for(TIMEOUT + 0.1)                       # a fresh stream: the node's estimate starts over
    sent = stream.now_ns()
    stamps, positions, quaternions = motion_samples(40, sent)
    send_stream(stream, stamps, positions, quaternions)
    stream.spin_for(0.05)
    rates = [numpy_estimate(stamps, positions, quaternions, k) for k in range(len(stamps))]
    twist, accel = np.array([r[0] for r in rates]), np.array([r[1] for r in rates])
    assert np.abs(accel[WINDOW:]).max() > 0.1 and np.abs(twist[WINDOW:, 3:]).max() > 0.05   # a real motion
    expected = stream.manipulator.solve(positions, quaternions, twist, accel)
    _, lengths, velocities, forces = efforts_since(stream, sent)
    found = matching(forces, expected.forces)
    live = found[found >= 0]
    assert len(live) >= 0.9 * len(found) - 2, 'efforts that are no sample\'s'   # the rest: the last one at rest
    assert len(set(live.tolist())) >= len(stamps) // 2 and live[-1] == len(stamps) - 1
    np.testing.assert_allclose(velocities[found >= 0], expected.velocities[live], rtol=0, atol=1e-10)
    # Without the estimate (the poses at rest) the forces would differ by newtons: the estimate is what is used.
    rest = stream.manipulator.solve(positions, quaternions, np.zeros_like(twist), np.zeros_like(accel)).forces
    assert np.abs(rest[WINDOW:] - expected.forces[WINDOW:]).max() > 0.5

    # The rolling JointTrajectory of each sample: point 0 the tick's solution, point 1 one period later at
    # constant actuator acceleration, h the mean interval of the window's stamps.
    rolled = [m for _, m in stream.joint_trajectories if time_ns(m.header.stamp) > sent]
    assert len(rolled) >= len(stamps) // 2
    for msg in rolled:
        assert msg.joint_names == [f'leg{i}' for i in range(1, 7)] and len(msg.points) == 2
        first, second = msg.points
        k = int(matching(np.array([first.effort]), expected.forces)[0])
        assert k >= 0
        window = stamps[max(0, k - WINDOW + 1):k + 1]
        h = (window[-1] - window[0]) * 1e-9 / (len(window) - 1) if len(window) > 1 else 1 / 200.0
        L, dL, ddL = expected.lengths[k], expected.velocities[k], expected.accelerations[k]
        np.testing.assert_allclose(first.positions, L, rtol=0, atol=1e-12)
        np.testing.assert_allclose(first.velocities, dL, rtol=0, atol=1e-10)
        np.testing.assert_allclose(first.accelerations, ddL, rtol=0, atol=1e-8)
        assert time_ns(first.time_from_start) == 0 and abs(time_ns(second.time_from_start) - h * 1e9) <= 1.0
        np.testing.assert_allclose(second.positions, L + h * dL + 0.5 * h * h * ddL, rtol=0, atol=1e-12)
        np.testing.assert_allclose(second.velocities, dL + h * ddL, rtol=0, atol=1e-10)
        assert list(second.effort) == list(first.effort) and list(second.accelerations) == list(first.accelerations)

    # After setpoint_timeout: the last pose at rest.
    stream.spin_for(TIMEOUT + 0.2)
    held = stream.manipulator.solve(positions[-1], quaternions[-1], np.zeros(6), np.zeros(6)).forces
    np.testing.assert_allclose(stream.efforts[-1][1].effort, held, rtol=0, atol=1e-9)
    assert diagnostic_values(stream.diagnostics[-1][1])['state'] == 'holding a stream sample at rest'
    assert 'set-point timed out (setpoint_timeout): holding its pose at rest' in stream.node_process.output()


@pytest.mark.parametrize('stamped', [True, False], ids=['stamped alike', 'unstamped'])
def test_twist_and_acceleration_streams_replace_the_estimate_in_either_order(stream, stamped):
    """Stamped alike, a pose and its twist and acceleration are combined exactly whatever order they come in (what a
    lower-mobility mechanism needs); unstamped, the latest of each, so a tick between the messages of one sample
    may mix a pose with its neighbours' twist or acceleration."""
    stream.spin_for(TIMEOUT + 0.1)
    sent = stream.now_ns()
    stamps, positions, quaternions = motion_samples(12, sent, seed=3)
    rng = np.random.default_rng(4)
    twist, accel = rng.normal(0.0, 0.05, (12, 6)), rng.normal(0.0, 0.5, (12, 6))

    def rates(k):
        for kind, value in (('twist', twist[k]), ('accel', accel[k])):
            stream.pubs[kind].publish(rates_message(kind, value, stamp_ns=stamps[k] if stamped else 0))
            stream.spin_for(0.003)
    for k in range(12):                 # samples 0..5: twist and accel before their pose; 6..11: after it
        if k < 6:
            rates(k)
        stream.pubs['pose'].publish(pose_message(stamps[k], positions[k], quaternions[k]))
        stream.spin_for(0.003)
        if k >= 6:
            rates(k)
        stream.spin_for(0.02)
    expected = stream.manipulator.solve(positions, quaternions, twist, accel).forces
    _, _, _, forces = efforts_since(stream, sent)
    found = matching(forces, expected)
    first = np.argmax(found >= 0)                # (before it: the previous test's pose, still held)
    assert len(set(found.tolist()) - {-1}) >= 8 and 11 in found.tolist()
    if stamped:
        assert np.all(found[first:] >= 0), 'a pose combined with another sample\'s twist or acceleration'
    else:
        combos = [(i, j, k) for i in range(12) for j in (i - 1, i, i + 1) for k in (i - 1, i, i + 1)
                  if 0 <= j < 12 and 0 <= k < 12]
        i, j, k = np.array(combos).T
        mixed = stream.manipulator.solve(positions[i], quaternions[i], twist[j], accel[k]).forces
        assert np.all(matching(forces[first:], mixed) >= 0)


def test_the_latest_message_wins_between_streams_and_trajectories(stream):
    stream.spin_for(TIMEOUT + 0.1)
    times = np.array([0.0, 2.0])
    position = np.array([[0.0, 0.0, 0.85], [0.03, 0.0, 0.9]])
    quaternion = np.array([[0.0, 0.0, 0.0, 1.0], matrix_to_quaternion(exp_so3(np.array([0.0, 0.05, 0.0])))])
    start = stream.now_ns()
    stream.pubs['trajectory'].publish(trajectory_message(times, position, quaternion, stamp_ns=start))
    stream.spin_until(lambda: len(stream.joint_trajectories) and time_ns(stream.joint_trajectories[-1][1].header.stamp)
                      == start, 5.0, 'the trajectory taken in')
    sent = stream.now_ns()
    pose = (np.array([0.01, -0.01, 0.86]), np.array([0.0, 0.0, 0.0, 1.0]))
    stream.pubs['pose'].publish(pose_message(sent, *pose))
    at_pose = stream.manipulator.solve(*pose, np.zeros(6), np.zeros(6)).forces
    stream.spin_until(lambda: np.allclose(stream.efforts[-1][1].effort, at_pose, rtol=0, atol=1e-9), 5.0,
                      'the stream taking over')
    again = stream.now_ns()
    stream.pubs['trajectory'].publish(trajectory_message(times, position, quaternion, stamp_ns=again))
    stream.spin_until(lambda: not np.allclose(stream.efforts[-1][1].effort, at_pose, rtol=0, atol=1e-6), 5.0,
                      'the trajectory taking over')
    output = stream.node_process.output()
    assert 'the pose stream takes over from the trajectory (the latest message wins)' in output
    assert 'the trajectory takes over from the pose stream (the latest message wins)' in output
    values = diagnostic_values(stream.diagnostics[-1][1])
    assert int(values['stream samples']) > 0


def test_a_lower_mobility_mechanism_follows_a_stream_with_its_twist_and_acceleration():
    """The paper's 3-DOF mechanism: poses with their exact twists and accelerations, stamped alike (in the order
    twist, pose, accel), are combined exactly, so every tick's sample is one its joints allow: no tick fails, the
    efforts are solve's. (Its independent_coordinates are configured, so each sample is projected: these, which its
    joints allow, onto themselves; poses alone: test_node_lower_mobility.)"""
    domain = unique_domain_id()
    with node_process(domain, ros_args=['-p', 'rate_hz:=200.0', '-p', 'diagnostics_period:=0.2']) as node, \
            Client(domain) as client:
        efforts = client.record(JointState, '/pm_dynamics/efforts')
        diagnostics = client.record(DiagnosticArray, '/diagnostics')
        pubs = {kind: client.node.create_publisher(msg_type, f'/pm_dynamics/{kind}', 10)
                for kind, msg_type in (('pose', PoseStamped), ('twist', TwistStamped), ('accel', AccelStamped))}
        for publisher in pubs.values():
            client.spin_until(lambda: publisher.get_subscription_count() > 0, 15.0, publisher.topic_name)
        motion = paper_example.motion(np.arange(40) * 0.01 + 1.0)

        def send(k, stamp):
            pubs['twist'].publish(rates_message('twist', motion.twist[k], stamp_ns=stamp))
            pubs['pose'].publish(pose_message(stamp, motion.position[k], motion.quaternion[k]))
            pubs['accel'].publish(rates_message('accel', motion.accel[k], stamp_ns=stamp))
            client.spin_for(0.01)
        # The first sample until the node has one: its readers may match these (best-effort) writers a while after
        # they matched its readers, and lose what comes before (seen once under colcon test). Its repeats are refused
        # (a pose not after the previous one) or make the same sample; the others are stamped from then on, 10 ms
        # apart.
        first = client.now_ns()
        send(0, first)
        while not diagnostics or int(diagnostic_values(diagnostics[-1][1])['stream samples']) == 0:
            assert client.now_ns() - first < 10_000_000_000, 'the node never took the first stream sample'
            send(0, first)
        start = client.now_ns()
        for k in range(1, len(motion.t)):
            send(k, start + k * 10_000_000)
        client.spin_for(0.3)
        expected = Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml').solve(motion.position, motion.quaternion,
                                                                          motion.twist, motion.accel).forces
        _, _, _, forces = efforts_array(efforts)
        found = matching(forces, expected)
        assert np.all(found >= 0) and len(set(found.tolist())) >= 20
        values = diagnostic_values(diagnostics[-1][1])
        assert values['failed ticks'] == '0' and int(values['stream samples']) >= 30
        assert node.stop() == 0, node.output()


REFUSED = {
    'frame': (lambda now: pose_message(now, [0, 0, 0.85], [0, 0, 0, 1], frame_id='world'),
              "pose: header.frame_id is 'world', expected 'base'"),
    'nan': (lambda now: pose_message(now, [0, float('nan'), 0.85], [0, 0, 0, 1]),
            r'pose: the position is not finite: \[0.0, nan, 0.85\]'),
    'quaternion': (lambda now: pose_message(now, [0, 0, 0.85], [0, 0, 0, 0.5]),
                   r'pose: the orientation \[0.0, 0.0, 0.0, 0.5\] has norm 0.5, not 1'),
    'stamp back': (lambda now: pose_message(now - 10**9, [0, 0, 0.85], [0, 0, 0, 1]),
                   r'pose: header.stamp \d+\.\d{9} s is not after the previous pose\'s'),
    'stale': (lambda now: pose_message(now - 5 * 10**9, [0, 0, 0.85], [0, 0, 0, 1]),
              r'pose: header.stamp \d+\.\d{9} s is 5\.?\d* s before its receipt: older than setpoint_timeout \(0.3 s, '
              r'stamp_tolerance 1 s\)'),
    'implausible': (lambda now: pose_message(now, [0, 0, 1500.0], [0, 0, 0, 1]),
                    r"pose: the platform origin's distance \|p\| from the base origin = 1500 m is beyond "
                    r"limits.position"),
    'twist': (lambda now: rates_message('twist', [0, 0, float('inf'), 0, 0, 0]),
              r'twist: the twist is not finite: \[0.0, 0.0, inf'),
    'accel frame': (lambda now: rates_message('accel', [0] * 6, frame_id='tool'),
                    "accel: header.frame_id is 'tool', expected 'base'"),
}


@pytest.mark.parametrize('kind', REFUSED)
def test_a_bad_stream_message_is_refused_with_the_reason(stream, kind):
    make, reason = REFUSED[kind]
    now = stream.now_ns()
    stream.pubs['pose'].publish(pose_message(now, [0.0, 0.0, 0.85], [0.0, 0.0, 0.0, 1.0]))     # a good one first
    stream.spin_for(0.05)
    before = int(diagnostic_values(stream.diagnostics[-1][1])['rejected stream messages'])
    msg = make(stream.now_ns())
    stream.pubs['pose' if isinstance(msg, PoseStamped) else 'twist' if isinstance(msg, TwistStamped) else
                'accel'].publish(msg)
    stream.spin_until(lambda: int(diagnostic_values(stream.diagnostics[-1][1])['rejected stream messages']) > before,
                      5.0, 'the refusal in the diagnostics')
    assert re.match(reason, diagnostic_values(stream.diagnostics[-1][1])['last rejection'])
    assert stream.node_process.running()
