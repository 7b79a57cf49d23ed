"""pm_dynamics_node on the paper's 3-DOF mechanism (UP+SPR+SPU, independent coordinates z, rx, ry; real rclpy, the
node its own process): cubic and linear trajectories and a pose stream, which are not motions its joints allow, are
followed on the mechanism's motion (the node projects them: pm_dynamics.ros.lower_mobility), and the efforts equal
Manipulator.solve of the motion completed here from the independent coordinates of what was sent (sampled here with
motion.trajectory, or estimated as numpy does, then `complete`). A pose beyond projection_tolerance is refused with
its distance. ~/joint_states (lengths from solve of a known pose) give ~/measured_pose and ~/measured_twist equal to
that pose and twist; bad ones are refused. The same mechanism without independent_coordinates refuses such input as
before."""

import re

import numpy as np
import pytest
import yaml
from geometry_msgs.msg import PoseStamped, TwistStamped
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from pm_dynamics import Manipulator, MotionError
from pm_dynamics.motion import paper_example
from pm_dynamics.motion.trajectory import Trajectory
from pm_dynamics.pose.coordinates import COORDINATES, motion_to_coordinates
from pm_dynamics.ros.conversions import stamp, time_ns, trajectory_message
from pm_dynamics.ros.joint_trajectory import resampled_times

from ros_helpers import CONFIG, Client, diagnostic_values, efforts_array, node_process, unique_domain_id
from test_node import Session, paper_pose
from test_streams import WINDOW, numpy_estimate, pose_message

# Node and test reach the same projected motion by Newton to a residual of 1e-13 (pm_dynamics.tolerances) on a
# mechanism 1 m in size: poses agree to ~1e-13 m and rad, rates and accelerations (linear solves there) likewise,
# and the forces (~500 N, changing by ~1e3 N per m or rad of pose here) to ~1e-10 N; the node samples the trajectory
# in plain floats (trajectory_scalar), the test with numpy: equal to rounding (seen: 8e-13 N). The projection moves
# the sampled poses by 5e-9 (cubic) .. 1e-5 m (linear), and solve refuses the motion as sent.
FORCE_TOLERANCE = 1e-9
PROJECTION_TOLERANCE = 0.002     # m, rad: not the default (0.01), so the refusals show the setting is read
TIMEOUT = 0.3
JOINT_TRAJECTORY_RATE = 40.0
INDEPENDENT = [COORDINATES.index(name) for name in ('z', 'rx', 'ry')]
ARGS = ['-p', 'rate_hz:=200.0', '-p', 'diagnostics_period:=0.2', '-p', 'stamp_tolerance:=1.0', '-p',
        f'setpoint_timeout:={TIMEOUT}', '-p', f'stream_filter:={WINDOW}', '-p',
        f'projection_tolerance:={PROJECTION_TOLERANCE}', '-p', 'joint_trajectory_topic:=/jtc/joint_trajectory', '-p',
        f'joint_trajectory_rate:={JOINT_TRAJECTORY_RATE}',
        # Reliable: the node sees every pose sent, so that its rate estimate is the one computed here.
        '-p', 'qos_overrides./pm_dynamics/pose.subscription.reliability:=reliable']


@pytest.fixture(scope='module')
def lower():
    domain = unique_domain_id()
    with node_process(domain, ros_args=ARGS) as node, Client(domain) as client:
        session = Session(domain, node, client)
        session.manipulator = Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml')
        session.pose_pub = client.node.create_publisher(PoseStamped, '/pm_dynamics/pose', 10)
        session.joint_states_pub = client.node.create_publisher(JointState, '/pm_dynamics/joint_states', 10)
        session.measured_poses = client.record(PoseStamped, '/pm_dynamics/measured_pose')
        session.measured_twists = client.record(TwistStamped, '/pm_dynamics/measured_twist')
        session.joint_trajectories = client.record(JointTrajectory, '/jtc/joint_trajectory')
        for publisher in (session.trajectory_pub, session.pose_pub, session.joint_states_pub):
            client.spin_until(lambda: publisher.get_subscription_count() > 0, 15.0, publisher.topic_name)
        client.spin_until(lambda: session.diagnostics, 5.0, 'diagnostics')
        yield session
        assert node.stop() == 0, node.output()


def count(session, key):
    return int(diagnostic_values(session.diagnostics[-1][1])[key])


def send_accepted(session, make, delay=0.5):
    """Send make(start_ns) (a trajectory starting `delay` s from now) until the node's diagnostics count it accepted
    (the first message on a topic can be lost while discovery completes); returns (start, the client's time when
    the acceptance was seen)."""
    session.next_diagnostics()
    accepted, rejected = count(session, 'accepted trajectories'), count(session, 'rejected trajectories')
    for _ in range(3):
        start = session.client.now_ns() + int(delay * 1e9)
        session.send(make(start))
        try:
            session.client.spin_until(lambda: count(session, 'accepted trajectories') > accepted
                                      or count(session, 'rejected trajectories') > rejected, 3.0, 'the acceptance')
        except AssertionError:
            continue
        values = diagnostic_values(session.diagnostics[-1][1])
        assert count(session, 'accepted trajectories') > accepted, f'refused: {values["last rejection"]}'
        return start, session.client.now_ns()
    raise AssertionError(f'the node never took the trajectory in: {session.node.output()}')


def completed_solve(manipulator, position, quaternion, twist, accel):
    """solve() of the motion completed from the independent coordinates (z, rx, ry) of the given motion (N samples)."""
    q, dq, ddq = motion_to_coordinates(position, quaternion, twist, accel)
    completed = manipulator.complete(q[:, INDEPENDENT], dq[:, INDEPENDENT], ddq[:, INDEPENDENT])
    return manipulator.solve(completed.position, completed.quaternion, completed.twist, completed.accel), completed


def paper_points(kind, rate_hz=10.0, duration=2.0, offset=1.0):
    """Points of the paper's motion (poses its joints allow) every 1 / rate_hz s, with their twists ('cubic') or
    poses only ('linear'): times, position, quaternion, twist or None."""
    times = np.arange(0.0, duration + 1e-9, 1.0 / rate_hz)
    m = paper_example.motion(times + offset)
    return times, m.position, m.quaternion, m.twist if kind == 'cubic' else None


@pytest.mark.parametrize('kind', ['cubic', 'linear'])
def test_a_cubic_or_linear_trajectory_is_followed_on_the_mechanisms_motion(lower, kind):
    times, position, quaternion, twist = paper_points(kind)
    start, seen = send_accepted(lower, lambda start: trajectory_message(times, position, quaternion, twist,
                                                                        stamp_ns=start))
    stamps, lengths, velocities, efforts = lower.efforts_after(max(start, seen), count=150)
    t = (stamps - start) * 1e-9
    assert t.max() < times[-1], 'the efforts must be along the trajectory, not at its end'
    sent = Trajectory(times, position, quaternion, twist).sample(t)
    with pytest.raises(MotionError, match='not one the mechanism can make'):   # as sent: not a motion it makes
        lower.manipulator.solve(sent.position, sent.quaternion, sent.twist, sent.accel)
    expected, completed = completed_solve(lower.manipulator, sent.position, sent.quaternion, sent.twist, sent.accel)
    np.testing.assert_allclose(efforts, expected.forces, rtol=0, atol=FORCE_TOLERANCE)
    np.testing.assert_allclose(lengths, expected.lengths, rtol=0, atol=1e-12)
    np.testing.assert_allclose(velocities, expected.velocities, rtol=0, atol=1e-10)
    assert np.abs(completed.position - sent.position).max() > 1e-9     # the interpolated poses were moved too
    # Its JointTrajectory (for joint_trajectory_controller), made at its intake: the same projected motion.
    lower.client.spin_until(lambda: any(time_ns(m.header.stamp) == start for _, m in lower.joint_trajectories), 5.0,
                            'its JointTrajectory')
    msg = next(m for _, m in lower.joint_trajectories if time_ns(m.header.stamp) == start)
    grid = resampled_times(times, JOINT_TRAJECTORY_RATE)
    on_grid = Trajectory(times, position, quaternion, twist).sample(grid)
    expected, _ = completed_solve(lower.manipulator, on_grid.position, on_grid.quaternion, on_grid.twist,
                                  on_grid.accel)
    assert [time_ns(point.time_from_start) for point in msg.points] == [round(t * 1e9) for t in grid]
    np.testing.assert_allclose([point.effort for point in msg.points], expected.forces, rtol=0, atol=FORCE_TOLERANCE)
    np.testing.assert_allclose([point.accelerations for point in msg.points], expected.accelerations, rtol=0,
                               atol=1e-10)
    values = diagnostic_values(lower.next_diagnostics())
    assert values['failed ticks'] == '0' and values['state'] == 'following'


def test_a_tick_whose_sample_is_beyond_the_tolerance_publishes_nothing_and_is_counted(lower):
    """Two points at home_pose with the same velocity along x (a dependent coordinate): the cubic between them,
    x = vT (s - 3 s^2 + 2 s^3), is back on the motion at its points and halfway (the intake's check passes) but up to
    0.0096 m off it near s = 0.21 and 0.79: those ticks refuse their sample, publish nothing and are counted."""
    position, quaternion = np.array([[0.0, 0.0, 1.0]] * 2), np.array([[0.0, 0.0, 0.0, 1.0]] * 2)
    twist = np.array([[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]] * 2)
    failed = count(lower, 'failed ticks')
    start, seen = send_accepted(lower, lambda start: trajectory_message([0.0, 1.0], position, quaternion, twist,
                                                                        stamp_ns=start))
    lower.client.spin_until(lambda: count(lower, 'failed ticks') > failed + 20 and time_ns(
        lower.efforts[-1][1].header.stamp) > start + 1_100_000_000, 10.0, 'the trajectory and the failed ticks')
    message = lower.next_diagnostics()
    values = diagnostic_values(message)
    assert re.match(r"^t = 0\.\d+ s: the pose is 0\.00\d+ m and \S+ rad from the mechanism's motion with its "
                    rf'independent coordinates, beyond the projection tolerance {PROJECTION_TOLERANCE:g} \(m, rad\)$',
                    values['last tick failure']), values['last tick failure']
    stamps, _, _, efforts = efforts_array([m for m in lower.efforts
                                           if max(start, seen) < time_ns(m[1].header.stamp) < start + 1_000_000_000])
    sent = Trajectory([0.0, 1.0], position, quaternion, twist).sample((stamps - start) * 1e-9)
    distance = lower.manipulator.project(sent.position, sent.quaternion, sent.twist, sent.accel, 1.0).distance
    assert np.all(distance <= PROJECTION_TOLERANCE)       # published: only the ticks whose sample was within it
    expected, _ = completed_solve(lower.manipulator, sent.position, sent.quaternion, sent.twist, sent.accel)
    np.testing.assert_allclose(efforts, expected.forces, rtol=0, atol=FORCE_TOLERANCE)
    ticks = (1_000_000_000 - max(seen - start, 0)) * 200 // 1_000_000_000
    assert len(stamps) < 0.5 * ticks, 'most ticks of this trajectory are beyond the tolerance'


def test_a_pose_stream_is_followed_on_the_mechanisms_motion(lower):
    """Poses alone (the twist and acceleration estimated by the node from the last WINDOW poses, as numpy's
    least-squares parabola gives them here), with an offset in x (a dependent coordinate) of up to 1 mm."""
    client = lower.client
    client.spin_for(TIMEOUT + 0.1)                 # a fresh stream: the node's estimate starts over
    rng = np.random.default_rng(7)
    stamps = client.now_ns() + np.cumsum(rng.integers(7_000_000, 13_000_000, 40))
    motion = paper_example.motion(2.0 + (stamps - stamps[0]) * 1e-9)
    positions = motion.position + 1e-3 * np.sin(np.arange(40))[:, None] * [1.0, 0.0, 0.0]
    quaternions = motion.quaternion
    for k in range(len(stamps)):
        lower.pose_pub.publish(pose_message(stamps[k], positions[k], quaternions[k]))
        client.spin_for(0.01)
    client.spin_for(0.05)
    rates = [numpy_estimate(stamps, positions, quaternions, k) for k in range(len(stamps))]
    twist, accel = np.array([r[0] for r in rates]), np.array([r[1] for r in rates])
    with pytest.raises(MotionError):          # as sent: not a motion its joints allow
        lower.manipulator.solve(positions, quaternions, twist, accel)
    expected, _ = completed_solve(lower.manipulator, positions, quaternions, twist, accel)
    _, _, velocities, forces = efforts_array([m for m in lower.efforts if time_ns(m[1].header.stamp) > stamps[0]])
    distance = np.abs(forces[:, None, :] - expected.forces[None, :, :]).max(-1)
    found = np.where(distance.min(1) <= FORCE_TOLERANCE, distance.argmin(1), -1)
    first = np.argmax(found >= 0)            # (before it: the previous input, still followed)
    live = found[first:]
    assert np.mean(live >= 0) >= 0.9 and len(set(live.tolist())) >= len(stamps) // 2 and live[-1] == len(stamps) - 1
    np.testing.assert_allclose(velocities[first:][live >= 0], expected.velocities[live[live >= 0]], rtol=0, atol=1e-10)
    # (Diagnostics come every 0.2 s: the last one may not count the last samples yet.)
    client.spin_until(lambda: count(lower, 'stream samples') >= 30, 2.0, '30 stream samples counted')


def test_a_pose_beyond_projection_tolerance_is_refused_with_its_distance(lower):
    position, quaternion = paper_pose(0.1, -0.05, 1.0)
    far = position[0] + [0.005, 0.0, 0.0]                  # x is a dependent coordinate: 5 mm off the motion
    reason = (r"the pose is 0.005 m and \S+ rad from the mechanism's motion with its independent coordinates, "
              rf'beyond the projection tolerance {PROJECTION_TOLERANCE:g} \(m, rad\)$')
    lower.client.spin_for(TIMEOUT + 0.1)
    lower.pose_pub.publish(pose_message(lower.client.now_ns(), position[0] + [0.001, 0.0, 0.0], quaternion[0]))
    held = lower.manipulator.solve(position[0], quaternion[0], np.zeros(6), np.zeros(6)).forces   # 1 mm: projected
    lower.client.spin_until(lambda: np.allclose(lower.efforts[-1][1].effort, held, rtol=0, atol=FORCE_TOLERANCE),
                            5.0, 'the projected pose')
    for kind, send in (('pose', lambda: lower.pose_pub.publish(pose_message(lower.client.now_ns(), far,
                                                                            quaternion[0]))),
                       ('trajectory', lambda: lower.send(trajectory_message([0.0], far[None], quaternion)))):
        key = 'rejected stream messages' if kind == 'pose' else 'rejected trajectories'
        before = count(lower, key)
        send()
        lower.client.spin_until(lambda: count(lower, key) > before, 5.0, f'the {kind} refused')
        last = diagnostic_values(lower.diagnostics[-1][1])['last rejection']
        assert re.match(rf'{kind}: ' + ('point 0: ' if kind == 'trajectory' else '') + reason, last), last
    assert np.allclose(lower.efforts[-1][1].effort, held, rtol=0, atol=FORCE_TOLERANCE)    # the last good input
    assert lower.node.running()


def joint_state(names, position, velocity=(), stamp_ns=0):
    msg = JointState(name=list(names), position=[float(v) for v in position], velocity=[float(v) for v in velocity])
    msg.header.stamp = stamp(stamp_ns)
    return msg


def same_rotation(q, other):
    return min(np.abs(q - other).max(), np.abs(q + other).max())


def test_joint_states_give_the_measured_pose_and_twist(lower):
    names = list(lower.manipulator.names)
    order = [2, 0, 1]                          # any order of the names
    for k, t in enumerate((1.3, 4.2, 7.9)):     # each continued from the one before
        m = paper_example.motion(np.array([t]))
        result = lower.manipulator.solve(m.position[0], m.quaternion[0], m.twist[0], m.accel[0])
        stamp_ns = lower.client.now_ns()
        rates = result.velocities[order] if k < 2 else ()
        poses, twists = len(lower.measured_poses), len(lower.measured_twists)
        extra = ['gripper'] if k == 1 else []     # a broadcaster's other joints: ignored
        lower.client.publish_when_matched(lower.joint_states_pub, joint_state(
            [names[i] for i in order] + extra, list(result.lengths[order]) + [0.02] * len(extra),
            list(rates) + [0.0] * (len(extra) if len(rates) else 0), stamp_ns))
        lower.client.spin_until(lambda: len(lower.measured_poses) > poses, 5.0, 'the measured pose')
        pose = lower.measured_poses[-1][1]
        assert time_ns(pose.header.stamp) == stamp_ns and pose.header.frame_id == 'base'
        p, o = pose.pose.position, pose.pose.orientation
        np.testing.assert_allclose([p.x, p.y, p.z], m.position[0], rtol=0, atol=1e-9)
        assert same_rotation(np.array([o.x, o.y, o.z, o.w]), m.quaternion[0]) <= 1e-9
        if k < 2:
            lower.client.spin_until(lambda: len(lower.measured_twists) > twists, 5.0, 'the measured twist')
            twist = lower.measured_twists[-1][1]
            assert twist.header.stamp == pose.header.stamp and twist.header.frame_id == 'base'
            v, w = twist.twist.linear, twist.twist.angular
            np.testing.assert_allclose([v.x, v.y, v.z, w.x, w.y, w.z], m.twist[0], rtol=0, atol=1e-9)
        else:                                   # no velocities: no twist
            lower.client.spin_for(0.2)
            assert len(lower.measured_twists) == twists
    assert count(lower, 'measured poses') >= 3


BAD_JOINT_STATES = {
    'missing': (lambda L: joint_state(['l1', 'l2'], L[:2]), r"name misses the limbs 'l3' \(limbs.names: 'l1', "),
    'repeated': (lambda L: joint_state(['l1', 'l2', 'l2', 'l3'], list(L) + [1.0]), "name lists 'l2' more than once"),
    'sizes': (lambda L: joint_state(['l1', 'l2', 'l3'], L[:2]), 'position has 2 values for 3 names'),
    'velocity sizes': (lambda L: joint_state(['l1', 'l2', 'l3'], L, [0.0]), 'velocity has 1 values for 3 names'),
    'not finite': (lambda L: joint_state(['l1', 'l2', 'l3'], [L[0], float('nan'), L[2]]),
                   'position is not finite: l2 nan'),
    'no pose': (lambda L: joint_state(['l1', 'l2', 'l3'], [3.0, 0.2, 3.0]),
                r'no pose found for the lengths \[3, 0.2, 3\] m from home_pose'),
}


@pytest.mark.parametrize('kind', BAD_JOINT_STATES)
def test_bad_joint_states_are_refused_with_the_reason_and_nothing_is_published(lower, kind):
    make, reason = BAD_JOINT_STATES[kind]
    m = paper_example.motion(np.array([2.5]))
    lengths = lower.manipulator.solve(m.position[0], m.quaternion[0], np.zeros(6), np.zeros(6)).lengths
    before, poses = count(lower, 'rejected joint states'), len(lower.measured_poses)
    lower.client.publish_when_matched(lower.joint_states_pub, make(lengths))
    lower.client.spin_until(lambda: count(lower, 'rejected joint states') > before, 5.0, 'the refusal')
    last = diagnostic_values(lower.diagnostics[-1][1])['last rejection']
    assert last.startswith('joint_states: ') and re.search(reason, last), last
    assert len(lower.measured_poses) == poses
    assert lower.node.running()


# -- the same mechanism without independent_coordinates: input taken as it is sent (and refused as before) ---------

@pytest.fixture(scope='module')
def full_motion(tmp_path_factory):
    document = yaml.safe_load((CONFIG / 'up_spr_spu.yaml').read_text())
    del document['pm_dynamics']['ros__parameters']['independent_coordinates']
    params_file = tmp_path_factory.mktemp('full') / 'full.yaml'
    params_file.write_text(yaml.safe_dump(document))
    domain = unique_domain_id()
    with node_process(domain, params_file=params_file, ros_args=['-p', 'diagnostics_period:=0.2']) as node, \
            Client(domain) as client:
        session = Session(domain, node, client)
        client.spin_until(lambda: session.trajectory_pub.get_subscription_count() > 0, 15.0, 'the node')
        client.spin_until(lambda: session.diagnostics, 5.0, 'diagnostics')
        yield session
        assert node.stop() == 0, node.output()


def _shifted_twist(msg):
    msg.points[4].velocities[0].linear.x += 0.05
    return msg


@pytest.mark.parametrize('kind, reason', [
    ('linear', r'^trajectory: point 0: the twist is not one the mechanism can make.*send velocities and '
               r'accelerations, or configure independent_coordinates'),
    ('shifted twist', '^trajectory: point 4: the twist is not one the mechanism can make')])
def test_without_independent_coordinates_input_off_the_motion_is_refused(full_motion, kind, reason):
    if kind == 'linear':
        times, position, quaternion, _ = paper_points('linear')
        msg = trajectory_message(times, position, quaternion)
    else:
        times = np.arange(0.0, 1.0001, 0.1)
        m = paper_example.motion(times)
        msg = _shifted_twist(trajectory_message(times, m.position, m.quaternion, m.twist, m.accel))
    full_motion.next_diagnostics()
    before = count(full_motion, 'rejected trajectories')
    for _ in range(3):                      # (a first message can be lost while discovery completes)
        full_motion.send(msg)
        try:
            full_motion.client.spin_until(lambda: count(full_motion, 'rejected trajectories') > before, 3.0,
                                          'the refusal')
            break
        except AssertionError:
            continue
    last = diagnostic_values(full_motion.diagnostics[-1][1])['last rejection']
    assert re.search(reason, last), last
