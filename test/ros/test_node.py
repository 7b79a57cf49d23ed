"""pm_dynamics_node with real rclpy: the node runs as its own process (the installed console script), the test
client in this one. Published efforts are compared with Manipulator.solve on the motion sampled independently
(the paper's analytic motion at the stamped tick times, or the poses the tests chose)."""

import math
import os
import re
import shutil
import signal
from pathlib import Path

import numpy as np
import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from trajectory_msgs.msg import MultiDOFJointTrajectory

from pm_dynamics import Manipulator
from pm_dynamics.motion import paper_example
from pm_dynamics.model import load_parameter_file
from pm_dynamics.ros.conversions import time_ns, trajectory_message
from pm_dynamics.ros.demo_publisher import paper_trajectory_message
from pm_dynamics.motion.so3 import matrix_to_quaternion
from pm_dynamics.motion.trajectory import Trajectory

from ros_helpers import (CONFIG, Client, Process, ament_prefix, check_tick_scheduling, diagnostic_values, efforts_array,
                         installed_executable, node_process, params_file_for, unique_domain_id)

# Quintic interpolation of the paper's motion between its 100 Hz points is exact to ~1e-11 m/s^2 in the
# accelerations (test_trajectory), i.e. ~1e-9 N in the forces; the improved and classical models differ by 1e-6 ..
# 2e-4 N along the trajectory, so this tolerance tells them apart.
FORCE_TOLERANCE = 1e-7
STROKE = [0.5, 1.5]
# (stamp_tolerance: the tests stamp trajectories with the current time, and the machine is shared.)
PAPER_ARGS = ['-p', 'diagnostics_period:=0.2', '-p', 'setpoint_timeout:=0.5', '-p', f'limbs.l1.stroke:={STROKE}',
              '-p', 'max_trajectory_points:=1001', '-p', 'stamp_tolerance:=1.0']


def paper_manipulator():
    params = load_parameter_file(CONFIG / 'up_spr_spu.yaml')
    params['limbs.l1.stroke'] = STROKE
    return Manipulator.from_parameters(params)


def paper_pose(alpha, beta, z):
    """A pose the paper's mechanism can reach (Eq. 40, 44), as one-point arrays."""
    a, b, z = np.atleast_1d(alpha), np.atleast_1d(beta), np.atleast_1d(z)
    position = np.stack([z * np.tan(b) / np.cos(a), -z * np.tan(a), z], -1)
    return position, matrix_to_quaternion(paper_example.rotation(a, b))


def paper_expected(manipulator, stamps, start_ns, model=None):
    """solve() of the paper's motion at the stamps; before t = 0 and after the end: that point at rest."""
    t = (stamps - start_ns) * 1e-9
    motion = paper_example.motion(np.clip(t, 0.0, paper_example.DURATION))
    moving = ((t >= 0.0) & (t <= paper_example.DURATION))[:, None]
    return manipulator.solve(motion.position, motion.quaternion, motion.twist * moving, motion.accel * moving,
                             model=model)


class Session:
    """A node process and a client that talks to it."""

    def __init__(self, domain, node, client, name='pm_dynamics'):
        self.domain, self.node, self.client = domain, node, client
        self.efforts = client.record(JointState, f'/{name}/efforts')
        self.diagnostics = client.record(DiagnosticArray, '/diagnostics')
        self.trajectory_pub = client.node.create_publisher(MultiDOFJointTrajectory, f'/{name}/trajectory', 10)
        self.wrench_pub = client.node.create_publisher(WrenchStamped, f'/{name}/wrench', 10)
        self.parameters = AsyncParameterClient(client.node, name)

    def send(self, msg):
        self.client.publish_when_matched(self.trajectory_pub, msg)

    def efforts_after(self, stamp_ns, count=100, timeout=10.0):
        """Efforts stamped after stamp_ns: wait until `count` of them have come."""
        def fresh():
            return [m for m in self.efforts if time_ns(m[1].header.stamp) > stamp_ns]
        self.client.spin_until(lambda: len(fresh()) >= count, timeout, f'{count} efforts')
        return efforts_array(fresh())

    def taken_in(self, expected_forces, since_ns, timeout=10.0):
        """The stamp of the first efforts stamped after since_ns whose forces are expected_forces(stamps (N,))
        (N, n). The node checks a new message on its intake thread while the ticks go on with the current
        trajectory, so this is when it took in the message just sent: compare efforts from there on."""
        checked = [0]

        def first():
            fresh = [m for m in self.efforts[checked[0]:] if time_ns(m[1].header.stamp) > since_ns]
            if fresh:
                stamps, _, _, efforts = efforts_array(fresh)
                matching = np.all(np.abs(efforts - expected_forces(stamps)) <= FORCE_TOLERANCE, axis=1)
                if matching.any():
                    return stamps[np.argmax(matching)]
            checked[0] = len(self.efforts)
            return None
        found = []
        self.client.spin_until(lambda: found.append(first()) or found[-1] is not None, timeout,
                               'efforts of the new trajectory')
        return found[-1]

    def next_diagnostics(self, timeout=5.0):
        seen = len(self.diagnostics)
        self.client.spin_until(lambda: len(self.diagnostics) > seen, timeout, 'diagnostics')
        return self.diagnostics[-1][1]

    def call(self, request, *args):
        """A parameter service request (set_parameters, describe_parameters, ...) -> its response."""
        assert self.parameters.wait_for_services(timeout_sec=10.0)
        future = getattr(self.parameters, request)(*args)
        self.client.spin_until(future.done, 10.0, f'the {request} response')
        return future.result()

    def set_parameters(self, *parameters):
        return self.call('set_parameters', list(parameters)).results


@pytest.fixture(scope='module')
def paper():
    domain = unique_domain_id()
    with node_process(domain, ros_args=PAPER_ARGS) as node, Client(domain) as client:
        session = Session(domain, node, client)
        client.spin_until(lambda: session.trajectory_pub.get_subscription_count() > 0, 15.0, 'the node')
        client.spin_for(0.5)
        session.efforts_before_trajectory = len(session.efforts)
        session.idle_diagnostics = [diagnostic_values(m) for _, m in session.diagnostics]
        session.manipulator = paper_manipulator()
        session.start_ns = None
        yield session
        assert node.stop() == 0, node.output()


def follow_paper(session, delay=0.4):
    """Send the paper's trajectory, starting `delay` s from now, and wait for the node to accept it (its diagnostics
    count it); returns its start (ns). The first message on a new topic can be lost while discovery completes (the
    publisher has matched the node's reader, the reader not yet the publisher): unseen after a while, it is sent
    again."""
    def count(key):
        return int(diagnostic_values(session.diagnostics[-1][1])[key])
    session.next_diagnostics()
    accepted, rejected = count('accepted trajectories'), count('rejected trajectories')
    for _ in range(3):
        session.start_ns = session.client.now_ns() + int(delay * 1e9)
        session.send(paper_trajectory_message(stamp_ns=session.start_ns))
        try:
            session.client.spin_until(lambda: count('accepted trajectories') > accepted
                                      or count('rejected trajectories') > rejected, 3.0, 'the acceptance')
        except AssertionError:
            continue
        values = diagnostic_values(session.diagnostics[-1][1])
        assert count('accepted trajectories') > accepted, f'the paper trajectory was refused: {values}'
        return session.start_ns
    raise AssertionError(f'the node never took the paper trajectory in: {session.node.output()}')


def test_nothing_is_published_before_a_trajectory(paper):
    assert paper.efforts_before_trajectory == 0
    assert paper.idle_diagnostics and all(d['state'] == 'idle: no trajectory yet' for d in paper.idle_diagnostics)


def test_paper_trajectory_efforts_equal_solve_at_the_stamped_ticks(paper):
    start = follow_paper(paper, delay=0.8)      # the node's first trajectory: nothing to follow before it
    stamps, lengths, velocities, efforts = paper.efforts_after(start + int(0.3e9), count=200)
    before, _, _, held = paper.efforts_after(0, count=1)
    before_start = before < start
    assert before_start.any(), 'the trajectory was stamped in the future: the first point must be held till then'
    assert np.all(np.diff(stamps) > 0)
    assert [m.name for _, m in paper.efforts[-3:]] == [['l1', 'l2', 'l3']] * 3
    expected = paper_expected(paper.manipulator, stamps, start)
    np.testing.assert_allclose(efforts, expected.forces, rtol=0, atol=FORCE_TOLERANCE)
    np.testing.assert_allclose(lengths, expected.lengths, rtol=0, atol=1e-12)
    np.testing.assert_allclose(velocities, expected.velocities, rtol=0, atol=1e-10)
    # Before its start: the first point at rest.
    rest = paper_expected(paper.manipulator, before[before_start], start)
    np.testing.assert_allclose(held[before_start], rest.forces, rtol=0, atol=FORCE_TOLERANCE)
    assert np.all(rest.velocities == 0.0)


def _shifted_position(msg):
    msg.points[4].transforms[0].translation.x += 0.05
    return msg


def _swapped_times(msg):
    msg.points[7].time_from_start, msg.points[8].time_from_start = msg.points[8].time_from_start, \
        msg.points[7].time_from_start
    return msg


def _nan_position(msg):
    msg.points[5].transforms[0].translation.y = math.nan
    return msg


def _zero_quaternion(msg):
    rotation = msg.points[3].transforms[0].rotation
    rotation.x = rotation.y = rotation.z = rotation.w = 0.0
    return msg


def _missing_velocity(msg):
    msg.points[3].velocities = []
    return msg


def _two_transforms(msg):
    msg.points[2].transforms.append(msg.points[2].transforms[0])
    return msg


def _no_points(msg):
    msg.points = []
    return msg


def _two_joints(msg):
    msg.joint_names = ['platform', 'extra']
    return msg


def _overshooting():
    """Two admissible points (the motion at t = 0 with its twist scaled by -40 then 40, its acceleration by 1600)
    whose quintic between them leaves the reachable set: only the check halfway between the points sees it."""
    m = paper_example.motion(np.array([0.0]))
    return trajectory_message([0.0, 1.0], np.repeat(m.position, 2, 0), np.repeat(m.quaternion, 2, 0),
                              np.concatenate([-40.0 * m.twist, 40.0 * m.twist]), np.repeat(1600.0 * m.accel, 2, 0))


def _one_point(alpha, beta, z):
    position, quaternion = paper_pose(alpha, beta, z)
    return trajectory_message([0.0], position, quaternion, np.zeros((1, 6)), np.zeros((1, 6)))


BAD_TRAJECTORIES = {
    'nan': (lambda: _nan_position(paper_trajectory_message()), 'point 5: position is not finite'),
    'zero quaternion': (lambda: _zero_quaternion(paper_trajectory_message()),
                        r'point 3: quaternion \[0.0, 0.0, 0.0, 0.0\] has norm 0'),
    'joint count': (lambda: _two_joints(paper_trajectory_message(rate_hz=10.0)),
                    r"joint_names is \['platform', 'extra'\], expected \['platform'\]"),
    'two transforms': (lambda: _two_transforms(paper_trajectory_message(rate_hz=10.0)),
                       r'point 2: 2 transforms, expected 1 \(one joint\)'),
    'no points': (lambda: _no_points(paper_trajectory_message(rate_hz=10.0)), 'the trajectory has no points'),
    'joint name': (lambda: paper_trajectory_message(joint='tool', rate_hz=10.0),
                   r"joint_names is \['tool'\], expected \['platform'\]"),
    'frame': (lambda: paper_trajectory_message(frame_id='world', rate_hz=10.0),
              "header.frame_id is 'world', expected 'base'"),
    'out of stroke': (lambda: _one_point(0.0, 0.0, 1.6), 'point 0, limb l1: length 1.6 m is above its stroke maximum'),
    'unreachable': (lambda: _one_point(-1.5, 1.5, 0.59847),
                    'point 0: the mechanism cannot reach z = 0.59847, rx = -1.5, ry = 1.5 from home_pose'),
    'pose off its motion': (lambda: _shifted_position(paper_trajectory_message()),
                            r"point 4: the pose is 0.05 m and \S+ rad from the mechanism's motion with its "
                            r'independent coordinates, beyond the projection tolerance 0.01 \(m, rad\)'),
    'overshoot between points': (_overshooting, r'^trajectory: between points 0 and 1 \(t = 0.5 s\): '),
    'times not increasing': (lambda: _swapped_times(paper_trajectory_message()),
                             "point 8: time_from_start 0.07 s is not after point 7's 0.08 s"),
    'mixed points': (lambda: _missing_velocity(paper_trajectory_message(rate_hz=10.0)),
                     'point 3 has 0 velocities, point 0 has 1'),
    'too many points': (lambda: paper_trajectory_message(rate_hz=100.1),
                        r'^trajectory: the trajectory has 1002 points, more than max_trajectory_points \(1001\)$'),
}


@pytest.mark.parametrize('kind', BAD_TRAJECTORIES)
def test_bad_trajectory_is_rejected_with_the_reason_and_the_current_one_goes_on(paper, kind):
    make, reason = BAD_TRAJECTORIES[kind]
    if paper.start_ns is None:
        follow_paper(paper)
    rejected = int(diagnostic_values(paper.next_diagnostics())['rejected trajectories'])
    sent = paper.client.now_ns()
    paper.send(make())
    paper.client.spin_until(
        lambda: int(diagnostic_values(paper.diagnostics[-1][1])['rejected trajectories']) > rejected, 5.0,
        'the rejection in diagnostics')
    values = diagnostic_values(paper.diagnostics[-1][1])
    assert values['rejected trajectories'] == str(rejected + 1)
    assert values['last rejection'].startswith('trajectory: ')
    assert re.search(reason, values['last rejection']), values['last rejection']
    stamps, _, _, efforts = paper.efforts_after(sent, count=20)
    np.testing.assert_allclose(efforts, paper_expected(paper.manipulator, stamps, paper.start_ns).forces,
                               rtol=0, atol=FORCE_TOLERANCE)
    assert 'rejected a trajectory message: ' in paper.node.output()
    assert paper.node.running()


def test_bad_wrench_is_rejected(paper):
    rejected = int(diagnostic_values(paper.next_diagnostics())['rejected wrenches'])
    msg = WrenchStamped()
    msg.header.frame_id = 'base'
    msg.wrench.force.z = math.inf
    paper.client.publish_when_matched(paper.wrench_pub, msg)
    paper.client.spin_until(lambda: int(diagnostic_values(paper.diagnostics[-1][1])['rejected wrenches'])
                            > rejected, 5.0, 'the rejection in diagnostics')
    values = diagnostic_values(paper.diagnostics[-1][1])
    assert values['last rejection'] == 'wrench: the wrench is not finite: [0.0, 0.0, inf, 0.0, 0.0, 0.0]'
    assert values['wrench applied'] == 'False'


def test_model_switches_at_run_time_and_bad_values_are_rejected(paper):
    try:
        results = paper.set_parameters(Parameter('model', Parameter.Type.STRING, 'classical'))
        assert results[0].successful, results[0].reason
        # A fresh start a little ahead (so that every tick stamped after it samples the new message), where the
        # models differ most (1e-4 N).
        sent = paper.client.now_ns()
        start = follow_paper(paper, delay=0.3)
        taken = paper.taken_in(lambda t: paper_expected(paper.manipulator, t, start, model='classical').forces, sent)
        stamps, _, _, efforts = paper.efforts_after(max(start, taken) - 1, count=100)
        classical = paper_expected(paper.manipulator, stamps, start, model='classical').forces
        improved = paper_expected(paper.manipulator, stamps, start, model='improved').forces
        assert np.abs(classical - improved).max() > 100 * FORCE_TOLERANCE   # the check below tells them apart
        np.testing.assert_allclose(efforts, classical, rtol=0, atol=FORCE_TOLERANCE)
        assert diagnostic_values(paper.next_diagnostics())['model'] == 'classical'

        bad = paper.set_parameters(Parameter('model', Parameter.Type.STRING, 'quantum'))[0]
        assert not bad.successful
        assert bad.reason == "model must be one of ['improved', 'classical'], got 'quantum'"
        wrong_type = paper.set_parameters(Parameter('model', Parameter.Type.INTEGER, 3))[0]
        assert not wrong_type.successful and 'type' in wrong_type.reason
        read_only = paper.set_parameters(Parameter('platform.mass', Parameter.Type.DOUBLE, 30.0))[0]
        assert not read_only.successful
        assert read_only.reason == 'Trying to set a read-only parameter: platform.mass.'
        assert diagnostic_values(paper.next_diagnostics())['model'] == 'classical'
    finally:
        assert paper.set_parameters(Parameter('model', Parameter.Type.STRING, 'improved'))[0].successful
    back = paper.client.now_ns()
    stamps, _, _, efforts = paper.efforts_after(back, count=50)
    np.testing.assert_allclose(efforts, paper_expected(paper.manipulator, stamps, start).forces, rtol=0,
                               atol=FORCE_TOLERANCE)


def test_parameters_are_declared_with_descriptors_and_only_model_is_writable(paper):
    names = paper.call('list_parameters', [], None).result.names
    params = load_parameter_file(CONFIG / 'up_spr_spu.yaml')
    assert set(params) | {'limbs.l1.stroke', 'rate_hz', 'base_frame', 'wrench_timeout'} <= set(names)
    wanted = ['model', 'rate_hz', 'wrench_timeout', 'platform.mass', 'limbs.l2.platform_axis', 'limbs.names',
              'max_trajectory_points']
    descriptors = {d.name: d for d in paper.call('describe_parameters', wanted).descriptors}
    assert [name for name in wanted if not descriptors[name].read_only] == ['model']
    assert all(descriptors[name].description for name in wanted)
    assert "one of ['improved', 'classical']" in descriptors['model'].additional_constraints
    rate = descriptors['rate_hz'].floating_point_range[0]
    assert (rate.from_value, rate.to_value) == (1.0, 10000.0)
    points = descriptors['max_trajectory_points'].integer_range[0]
    assert (points.from_value, points.to_value) == (1, 1_000_000)
    values = paper.call('get_parameters', ['limbs.names', 'platform.mass', 'limbs.l1.stroke',
                                           'max_trajectory_points']).values
    assert (list(values[0].string_array_value), values[1].double_value, list(values[2].double_array_value),
            values[3].integer_value) == (['l1', 'l2', 'l3'], 26.05, STROKE, 1001)


def test_demo_publisher_sends_the_paper_trajectory_once_or_in_a_loop(paper):
    sent = paper.client.record(MultiDOFJointTrajectory, '/pm_dynamics/trajectory')
    # Two subscriptions: the node's and this test's (so that this one surely hears the message too).
    with Process([installed_executable('pm_dynamics_demo_trajectory'), '--delay', '0.2', '--subscribers', '2'], paper.domain) as once:
        assert once.wait(timeout=20.0) == 0, once.output()
    paper.client.spin_until(lambda: sent, 5.0, 'the one-shot trajectory')
    assert len(sent[-1][1].points) == 1001 and sent[-1][1].points[-1].time_from_start.sec == 10

    with Process([installed_executable('pm_dynamics_demo_trajectory'), '--loop', '--subscribers', '2'], paper.domain) as loop:
        paper.client.spin_until(lambda: len(sent) >= 3, 10.0, 'two looped messages')
        paper.client.spin_for(0.3)
        assert loop.stop() == 0, loop.output()
    messages = [m for _, m in sent[1:]]
    start = time_ns(messages[0].header.stamp)
    assert all(time_ns(m.header.stamp) == start for m in messages)   # each message continues the last
    assert time_ns(messages[-1].points[-1].time_from_start) > time_ns(messages[0].points[-1].time_from_start)
    taken = paper.taken_in(lambda t: paper_expected(paper.manipulator, t, start).forces, start - 1)
    following = [m for m in paper.efforts if taken <= time_ns(m[1].header.stamp)]
    assert following[-1][0] > sent[2][0] + 0.2          # efforts from before and after the second message's arrival
    stamps, _, _, efforts = efforts_array(following)
    np.testing.assert_allclose(efforts, paper_expected(paper.manipulator, stamps, start).forces, rtol=0,
                               atol=FORCE_TOLERANCE)


def test_a_new_trajectory_replaces_the_current_one_and_its_end_is_held_at_rest(paper):
    t = np.arange(0.0, 0.3001, 0.01)
    m = paper_example.motion(t)
    start = paper.client.now_ns()
    paper.send(trajectory_message(t, m.position, m.quaternion, m.twist, m.accel, stamp_ns=start))
    rest = paper.manipulator.solve(m.position[-1], m.quaternion[-1], np.zeros(6), np.zeros(6))
    taken = paper.taken_in(lambda stamps: np.where((stamps[:, None] - start) * 1e-9 > t[-1], rest.forces,
                                                   paper_expected(paper.manipulator, stamps, start).forces), start)
    stamps, _, velocities, efforts = paper.efforts_after(max(taken, start + int(0.35e9)), count=30)
    np.testing.assert_allclose(efforts, np.tile(rest.forces, (len(stamps), 1)), rtol=0, atol=1e-9)
    assert np.all(velocities == 0.0)
    assert diagnostic_values(paper.next_diagnostics())['state'] == 'holding the last point'


def test_one_point_is_a_streaming_set_point_held_at_rest_after_its_timeout(paper):
    motion = paper_example.motion(np.array([2.0]))
    sent = paper.client.now_ns()
    paper.send(trajectory_message([0.0], motion.position, motion.quaternion, motion.twist, motion.accel))
    moving = paper.manipulator.solve(motion.position[0], motion.quaternion[0], motion.twist[0], motion.accel[0])
    paper.client.spin_until(lambda: paper.efforts and np.allclose(paper.efforts[-1][1].effort, moving.forces, rtol=0,
                                                                  atol=1e-9), 2.0,
                            'the set-point efforts')
    accepted = efforts_array(paper.efforts[-1:])[0][0]
    stamps, _, _, efforts = paper.efforts_after(accepted - 1, count=5)
    fresh = stamps < sent + int(0.45e9)      # setpoint_timeout is 0.5 s after receipt (receipt >= sent)
    assert fresh.sum() >= 5
    np.testing.assert_allclose(efforts[fresh], np.tile(moving.forces, (fresh.sum(), 1)), rtol=0, atol=1e-9)
    stamps, _, _, efforts = paper.efforts_after(sent + int(1.1e9), count=5)
    rest = paper.manipulator.solve(motion.position[0], motion.quaternion[0], np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(efforts, np.tile(rest.forces, (len(stamps), 1)), rtol=0, atol=1e-9)
    assert np.abs(rest.forces - moving.forces).max() > 1.0
    assert diagnostic_values(paper.next_diagnostics())['state'] == 'holding a set-point at rest'


def test_diagnostics_report_rates_compute_time_condition_and_counts(paper):
    motion = paper_example.motion(np.array([2.0]))
    paper.send(trajectory_message([0.0], motion.position, motion.quaternion))          # a pose held at rest
    held = paper.manipulator.solve(motion.position[0], motion.quaternion[0], np.zeros(6), np.zeros(6))
    paper.client.spin_until(lambda: paper.efforts and np.allclose(paper.efforts[-1][1].effort, held.forces, rtol=0,
                                                                  atol=1e-9), 2.0, 'the held efforts')
    paper.send(paper_trajectory_message(rate_hz=10.0, frame_id='map'))                  # rejected
    rejected = 'trajectory: header.frame_id is \'map\''
    paper.client.spin_until(lambda: diagnostic_values(paper.diagnostics[-1][1])['last rejection'].startswith(
        rejected), 5.0, 'the rejection')
    message = paper.next_diagnostics()
    status, values = message.status[0], diagnostic_values(message)
    assert status.name == '/pm_dynamics: inverse dynamics' and status.hardware_id == '/pm_dynamics'
    assert values['state'] == 'holding a set-point at rest' and values['model'] == 'improved'
    assert values['tick rate configured (Hz)'] == '500' and float(values['tick rate achieved (Hz)']) > 0.0
    compute = [float(values[f'compute time {k} (ms)']) for k in ('p50', 'mean', 'p99', 'max')]
    assert 0.0 < compute[0] <= compute[2] <= compute[3] and compute[1] <= compute[3]
    assert float(values['J_D condition number']) == pytest.approx(float(held.condition), rel=1e-5)
    assert float(values['trajectory age (s)']) >= 0.0 and float(values['trajectory arrival to first efforts (ms)']) > 0
    assert int(values['rejected trajectories']) >= 1 and values['last rejection'].startswith(rejected)
    assert int(values['accepted trajectories']) >= 2 and int(values['superseded trajectories']) >= 0
    parts = [float(values[f'{part} time p50 (ms)']) for part in ('sampling', 'solve', 'message fill', 'publish')]
    assert all(part > 0.0 for part in parts) and sum(parts) <= 1.01 * float(values['compute time p99 (ms)']) * 4
    assert float(values['longest interval between ticks (ms)']) > 0.0
    assert values['failed ticks'] == '0' and int(values['efforts published']) > 0
    assert values['wrench age (s)'] == 'none' and values['wrench applied'] == 'False'


def test_the_ticks_run_under_sched_fifo_and_the_intake_below_them(paper):
    values = diagnostic_values(paper.next_diagnostics())
    check_tick_scheduling(paper.node.process.pid, values['tick thread scheduling'], paper.node.output())


def test_with_thread_priority_0_every_thread_is_normally_scheduled():
    domain = unique_domain_id()
    with node_process(domain, ros_args=['-p', 'thread_priority:=0', '-p', 'diagnostics_period:=0.2']) as node, \
            Client(domain) as client:
        diagnostics = client.record(DiagnosticArray, '/diagnostics')
        client.spin_until(lambda: diagnostics, 15.0, 'diagnostics')
        check_tick_scheduling(node.process.pid, diagnostic_values(diagnostics[-1][1])['tick thread scheduling'],
                              node.output(), priority=0)
        assert node.stop() == 0, node.output()


# -- a second node: another mechanism (6-DOF), another node name, a remapped topic, the command output, a wrench ---

@pytest.fixture(scope='module')
def hexapod(tmp_path_factory):
    """The Stewart platform under the node name 'arm' (its own parameter file section), ~/trajectory remapped."""
    params_file = params_file_for('arm', tmp_path_factory.mktemp('arm'))
    domain = unique_domain_id()
    # (Its tests stamp trajectories with the current time: a tolerant stamp_tolerance, the machine is shared.)
    args = ['-r', '__node:=arm', '-r', '/arm/trajectory:=/planner/platform_path', '-p',
            'effort_command_topic:=/effort_controller/commands', '-p', 'wrench_timeout:=0.3', '-p', 'rate_hz:=200',
            '-p', 'stamp_tolerance:=1.0']
    with node_process(domain, params_file=params_file, ros_args=args) as node, Client(domain) as client:
        session = Session(domain, node, client, name='arm')
        session.trajectory_pub = client.node.create_publisher(MultiDOFJointTrajectory, '/planner/platform_path', 10)
        qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1)
        session.commands = client.record(Float64MultiArray, '/effort_controller/commands', qos)
        session.manipulator = Manipulator.from_yaml(params_file, node_name='arm')
        client.spin_until(lambda: session.trajectory_pub.get_subscription_count() > 0, 15.0, 'the node')
        yield session
        assert node.stop() == 0, node.output()


def hexapod_trajectory():
    """Two poses (linear interpolation: any twist is one a 6-DOF platform can make) around its home 0.85 m up."""
    times = np.array([0.0, 1.0])
    position = np.array([[0.0, 0.0, 0.85], [0.02, -0.01, 0.9]])
    quaternion = matrix_to_quaternion(np.array([np.eye(3), paper_example.rotation(np.array(0.05),
                                                                                   np.array(-0.03))]))
    return times, position, quaternion


def test_renamed_node_with_remapped_input_publishes_efforts_and_effort_commands(hexapod):
    times, position, quaternion = hexapod_trajectory()
    start = hexapod.client.now_ns()
    hexapod.send(trajectory_message(times, position, quaternion, stamp_ns=start))
    stamps, _, _, efforts = hexapod.efforts_after(start, count=40)
    sample = Trajectory(times, position, quaternion).sample((stamps - start) * 1e-9)
    expected = hexapod.manipulator.solve(sample.position, sample.quaternion, sample.twist, sample.accel)
    np.testing.assert_allclose(efforts, expected.forces, rtol=0, atol=1e-9)
    assert [m.name for _, m in hexapod.efforts[-1:]] == [[f'leg{i}' for i in range(1, 7)]]

    hexapod.client.spin_until(lambda: len(hexapod.commands) >= 20, 5.0, 'effort commands')
    published = {tuple(m.effort) for _, m in hexapod.efforts}
    assert all(tuple(m.data) in published for _, m in hexapod.commands)
    assert hexapod.commands[-1][1].layout.dim[0].size == 6
    info = hexapod.client.node.get_publishers_info_by_topic('/effort_controller/commands')
    assert len(info) == 1 and info[0].node_name == 'arm'
    assert info[0].qos_profile.reliability == ReliabilityPolicy.RELIABLE   # (discovery does not carry the depth)


def test_wrench_counts_until_it_is_stale(hexapod):
    times, position, quaternion = hexapod_trajectory()
    start = hexapod.client.now_ns()
    hexapod.send(trajectory_message(times[:1], position[:1], quaternion[:1], stamp_ns=start))   # hold home
    wrench = np.array([10.0, -20.0, -300.0, 1.0, 2.0, -3.0])
    msg = WrenchStamped()
    msg.header.frame_id = 'base'
    (msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z,
     msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z) = wrench.tolist()
    sent = hexapod.client.now_ns()
    hexapod.client.publish_when_matched(hexapod.wrench_pub, msg)
    loaded = hexapod.manipulator.solve(position[0], quaternion[0], np.zeros(6), np.zeros(6), wrench).forces
    bare = hexapod.manipulator.solve(position[0], quaternion[0], np.zeros(6), np.zeros(6)).forces
    hexapod.client.spin_until(lambda: hexapod.efforts and np.allclose(hexapod.efforts[-1][1].effort, loaded, rtol=0,
                                                                      atol=1e-9), 5.0,
                              'the loaded efforts')
    assert np.abs(loaded - bare).max() > 10.0
    # wrench_timeout is 0.3 s after receipt: efforts stamped 0.5 s after sending it are the unloaded ones.
    stamps, _, _, efforts = hexapod.efforts_after(sent + int(0.5e9), count=10)
    np.testing.assert_allclose(efforts, np.tile(bare, (len(stamps), 1)), rtol=0, atol=1e-9)


def test_a_tick_whose_sample_cannot_be_solved_publishes_nothing_and_is_reported(hexapod):
    """Both points (and the midpoint the message check solves) at home, with the same vertical velocity: the cubic
    between them, vT (s - 3 s^2 + 2 s^3), dips below the legs' stroke minimum (0.7 m) around s = 0.8 only."""
    times, position, quaternion = hexapod_trajectory()
    position, quaternion = np.repeat(position[:1], 2, 0), np.repeat(quaternion[:1], 2, 0)
    twist = np.tile([0.0, 0.0, 2.5, 0.0, 0.0, 0.0], (2, 1))
    start = hexapod.client.now_ns() + int(0.5e9)   # (taken in well before its start)
    hexapod.send(trajectory_message(times, position, quaternion, twist, stamp_ns=start))
    hexapod.efforts_after(start + int(1.1e9), count=5)
    stamps, _, _, efforts = efforts_array([m for m in hexapod.efforts
                                           if start <= time_ns(m[1].header.stamp) <= start + int(1.1e9)])
    t = (stamps - start) * 1e-9
    sample = Trajectory(times, position, quaternion, twist).sample(t)
    expected = hexapod.manipulator.solve(sample.position, sample.quaternion, sample.twist, sample.accel)   # all good
    np.testing.assert_allclose(efforts, expected.forces, rtol=0, atol=1e-9)
    assert not np.any((t > 0.72) & (t < 0.85)), 'published at ticks whose sample is out of stroke'
    assert np.any(t < 0.6) and np.any(t > 0.9), 'the ticks that can be solved are published'
    values = diagnostic_values(hexapod.next_diagnostics())
    assert int(values['failed ticks']) > 0 and 'below its stroke minimum 0.7 m' in values['last tick failure']
    hexapod.client.spin_until(lambda: any(m.status[0].level == DiagnosticStatus.ERROR for _, m in hexapod.diagnostics),
                              3.0, 'an ERROR status for the window with the failed ticks')
    assert 'ticks without efforts' in next(m.status[0].message for _, m in hexapod.diagnostics
                                           if m.status[0].level == DiagnosticStatus.ERROR)
    assert 'no efforts this tick: t = ' in hexapod.node.output()


# -- start-up with a bad configuration ---------------------------------------------------------------------------

def _without(parameter):
    def edit(document):
        section = document['pm_dynamics']['ros__parameters']
        *path, last = parameter.split('.')
        for key in path:
            section = section[key]
        del section[last]
    return edit


BAD_CONFIGURATIONS = {
    'missing': (_without('platform.mass'), [], 'bad configuration: platform.mass: missing (required)'),
    'invalid': (None, ['-p', 'limbs.l2.type:=SPX'], "bad configuration: limbs.l2.type: unknown limb type 'SPX'"),
    'unknown': (None, ['-p', 'rate_hs:=100.0'], 'bad configuration: rate_hs: unknown parameter'),
    'out of range': (None, ['-p', 'rate_hz:=0.0'], 'bad configuration: rate_hz: must be in [1, 10000], got 0'),
    'wrong type': (None, ['-p', 'base_frame:=3'], 'bad configuration: base_frame: must be a string, got 3'),
    'not an integer': (None, ['-p', 'max_trajectory_points:=1000.0'],
                       'bad configuration: max_trajectory_points: must be an integer, got 1000.0'),
    'too large': (None, ['-p', 'max_trajectory_points:=2000000'],
                  'bad configuration: max_trajectory_points: must be in [1, 1000000], got 2000000'),
    'no file': ('missing file', [], 'nowhere.yaml: cannot read the parameter file: No such file or directory (rcl: '
                                    "failed to initialize rcl: Couldn't parse params file"),
}


@pytest.mark.parametrize('kind', BAD_CONFIGURATIONS)
def test_bad_configuration_stops_the_node_with_a_message_naming_the_parameter(kind, tmp_path):
    edit, args, message = BAD_CONFIGURATIONS[kind]
    params_file = CONFIG / 'up_spr_spu.yaml'
    if edit == 'missing file':
        params_file = tmp_path / 'nowhere.yaml'
    elif edit is not None:
        document = yaml.safe_load(params_file.read_text())
        edit(document)
        params_file = tmp_path / 'edited.yaml'
        params_file.write_text(yaml.safe_dump(document))
    with node_process(unique_domain_id(), params_file=params_file, ros_args=args) as node:
        assert node.wait(timeout=30.0) == 1
        assert message in node.output()


@pytest.mark.parametrize('signal_number', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_a_signal_stops_the_node_cleanly_while_it_ticks(signal_number):
    """Ctrl-C, or the SIGTERM a launch sends after it, while the ticks publish: exit status 0, no traceback."""
    domain = unique_domain_id()
    with node_process(domain, ros_args=['-p', 'rate_hz:=1000.0']) as node, Client(domain) as client:
        efforts = client.record(JointState, '/pm_dynamics/efforts')
        publisher = client.node.create_publisher(MultiDOFJointTrajectory, '/pm_dynamics/trajectory', 10)
        client.publish_when_matched(publisher, paper_trajectory_message(stamp_ns=client.now_ns()))
        client.spin_until(lambda: len(efforts) >= 50, 10.0, 'efforts')
        node.process.send_signal(signal_number)
        assert node.wait(timeout=10.0) == 0, node.output()
        assert 'Traceback' not in node.output()


def test_the_console_scripts_are_found_where_an_installed_package_has_them():
    """A colcon install has them in <prefix>/lib/pm_dynamics (found through the ament index, as `ros2 run` finds
    them); a pip install in its environment's bin, on PATH. The tests above run those."""
    prefix = ament_prefix()
    for name in ('pm_dynamics_node', 'pm_dynamics_lifecycle_node', 'pm_dynamics_demo_trajectory'):
        path = installed_executable(name)
        assert path.is_file() and os.access(path, os.X_OK), path
        if prefix is not None and (prefix / 'lib' / 'pm_dynamics').is_dir():
            assert path == prefix / 'lib' / 'pm_dynamics' / name
        else:
            assert path == Path(shutil.which(name))


def test_with_use_sim_time_the_ticks_follow_the_simulated_clock_and_stamp_with_it():
    """The ticks read the node's clock (ROS time): with use_sim_time, /clock's time paces them and stamps their
    efforts, and a trajectory stamped 0 starts at its receipt in that time."""
    from rosgraph_msgs.msg import Clock
    domain = unique_domain_id()
    start_s = 1000.0          # far from the wall clock
    args = ['-p', 'use_sim_time:=true', '-p', 'rate_hz:=100.0', '-p', 'diagnostics_period:=0.2']
    with node_process(domain, ros_args=args) as node, Client(domain) as client:
        session = Session(domain, node, client)
        clock_pub = client.node.create_publisher(Clock, '/clock', 10)
        sim_ns = [int(start_s * 1e9)]

        def advance(seconds):       # 1 ms of simulated time per ~1 ms of this loop
            for _ in range(int(seconds * 1000)):
                sim_ns[0] += 1_000_000
                msg = Clock()
                msg.clock.sec, msg.clock.nanosec = divmod(sim_ns[0], 1_000_000_000)
                clock_pub.publish(msg)
                client.executor.spin_once(timeout_sec=0.001)
        client.spin_until(lambda: clock_pub.get_subscription_count() > 0 and
                          session.trajectory_pub.get_subscription_count() > 0, 15.0, 'the node')
        advance(0.5)
        m = paper_example.motion(np.array([1.3]))
        for _ in range(3):       # the first message on a new topic may be lost while discovery completes
            session.send(trajectory_message([0.0], m.position, m.quaternion))      # a pose: held at rest
            advance(1.0)
            if len(session.efforts) >= 20:
                break
        assert len(session.efforts) >= 20, node.output()
        stamps, _, _, efforts = efforts_array(session.efforts)
        assert np.all((stamps > start_s * 1e9) & (stamps <= sim_ns[0])), (stamps[:3], sim_ns[0])
        assert np.median(np.diff(stamps)) == 10_000_000        # 100 Hz of the simulated clock
        expected = paper_manipulator().solve(m.position[0], m.quaternion[0], np.zeros(6), np.zeros(6)).forces
        np.testing.assert_allclose(efforts, np.tile(expected, (len(stamps), 1)), rtol=0, atol=1e-9)
        assert node.stop() == 0, node.output()
