"""The node's trajectory intake (pm_dynamics.ros.intake) in this process, with a stand-in for the subscription: the
latest message wins, checked messages are handed over whole, refusals name the point, across slices too."""

import os
import threading
import time

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from pm_dynamics import Manipulator, MotionError
from pm_dynamics.errors import describe_first
from pm_dynamics.motion import paper_example
from pm_dynamics.model import load_parameter_file
from pm_dynamics.ros.conversions import trajectory_message
from pm_dynamics.ros.demo_publisher import paper_trajectory_message
from pm_dynamics.ros.intake import (TrajectoryIntake, checked_trajectory, ends_in_the_past,
                                    point_limit_problems)
from pm_dynamics.ros.scheduling import INTAKE_NICE_INCREMENT
from pm_dynamics.ros.trajectory_cdr import decode_trajectory
from pm_dynamics.motion.trajectory import STEP, Trajectory

from ros_helpers import CONFIG


class Messages:
    """Stands in for SerializedSubscription: take() hands out the queued serialized messages; once they are all
    taken, `then` are queued (and `arrived` set): they arrive while the last one taken is being checked."""

    def __init__(self, first, then=()):
        self.queue, self.then = list(first), list(then)
        self.arrived = threading.Event()
        self.arrived.set()

    def take(self):
        if self.queue:
            return self.queue.pop(0)
        if self.then:
            self.queue, self.then = self.then, []
            self.arrived.set()
        return None


class Logger:
    def __init__(self):
        self.lines = []

    def info(self, text, **_):
        self.lines.append(text)

    error = warn = info


class Clock:
    class Now:
        nanoseconds = 123_000_000_000

    def now(self):
        return self.Now()


class Node:
    """What the intake reads of the node."""

    def __init__(self, manipulator):
        self.manipulator, self.model = manipulator, 'improved'
        self.joint, self.base_frame, self.max_points = 'platform', 'base', 100_000
        self.stamp_tolerance_ns = 100_000_000
        self.projection_tolerance = None      # input taken as sent (test_lower_mobility: projected)
        self.logger, self.clock = Logger(), Clock()

    def get_logger(self):
        return self.logger

    def get_clock(self):
        return self.clock


@pytest.fixture(scope='module')
def paper():
    return Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml')


def set_point(t):
    m = paper_example.motion(np.array([t]))
    return serialize_message(trajectory_message([0.0], m.position, m.quaternion, m.twist, m.accel))


def run(node, subscription, until):
    """Run the intake until until(accepted, rejected) holds (at most 30 s); returns both lists."""
    accepted, rejected = [], []
    intake = TrajectoryIntake(node, subscription, accepted.append, rejected.append)
    deadline = time.monotonic() + 30.0
    while not until(accepted, rejected) and time.monotonic() < deadline:
        time.sleep(0.01)
    intake.stop()
    return accepted, rejected, intake


def test_a_message_arriving_while_one_is_checked_wins(paper):
    node = Node(paper)
    long_one = serialize_message(paper_trajectory_message(rate_hz=1000.0))        # 10 001 points
    accepted, rejected, intake = run(node, Messages([long_one], [set_point(2.0)]), lambda a, r: a or r)
    assert rejected == [] and len(accepted) == 1
    assert accepted[0].trajectory.times.size == 1                                 # the set-point, not the long one
    assert intake.superseded == 1
    assert any('arrived while one was being checked: the latest wins' in line for line in node.logger.lines)


def test_of_messages_waiting_together_only_the_latest_is_checked(paper):
    node = Node(paper)
    queued = [serialize_message(paper_trajectory_message(rate_hz=20.0)), set_point(1.0), set_point(3.0)]
    accepted, rejected, intake = run(node, Messages(queued), lambda a, r: a or r)
    expected = paper_example.motion(np.array([3.0]))
    np.testing.assert_array_equal(accepted[0].trajectory.position, expected.position)
    assert len(accepted) == 1 and intake.superseded == 2
    assert any('dropped 2 trajectory messages superseded before being checked' in line for line in node.logger.lines)


def test_an_accepted_set_point_carries_its_pose_at_rest_and_a_zero_stamp_starts_on_receipt(paper):
    node = Node(paper)
    accepted, _, _ = run(node, Messages([set_point(2.0)]), lambda a, r: a)
    state = accepted[0]
    assert state.start_ns == state.received_ns == Clock.Now.nanoseconds
    assert state.at_rest.twist is None
    np.testing.assert_array_equal(state.at_rest.position, state.trajectory.position)


def test_a_refused_message_is_reported_and_nothing_is_handed_over(paper):
    node = Node(paper)
    bad = paper_trajectory_message(rate_hz=10.0)
    bad.points[4].velocities[0].linear.x += 0.05
    accepted, rejected, _ = run(node, Messages([serialize_message(bad)]), lambda a, r: r)
    assert accepted == [] and rejected[0].startswith('point 4: the twist is not one the mechanism can make')


# -- the check in slices: the same reason as one batch solve of every point and midpoint ----------------------------

def long_points(count, edit):
    """`count` points of the paper's motion 1 ms apart (decoded from a serialized message), edited by edit(points)."""
    t = np.arange(count) * 1e-3
    m = paper_example.motion(t)
    data = serialize_message(trajectory_message(t, m.position, m.quaternion, m.twist, m.accel))
    points = decode_trajectory(data, 'platform', 'base', 10 ** 6)
    edit(points)
    return points


def _lift(index):
    def edit(points):
        points.position[index, 2] += 1.0          # l1 beyond its stroke there (and at the midpoints beside)
    return edit


def _fast(index):
    def edit(points):
        points.twist[index] *= 3.0                # a twist the 3-DOF mechanism cannot make
    return edit


def _overshoot(points):
    """The last two points 1 s apart at the first pose, with twists -40 and 40 times the motion's, accelerations
    1600 times: each point can be made, the quintic between them cannot (a problem of a midpoint only)."""
    points.times[-2:] = points.times[-3] + np.array([1.0, 2.0])
    points.position[-2:], points.quaternion[-2:] = points.position[0], points.quaternion[0]
    points.twist[-2:] = np.outer([-40.0, 40.0], points.twist[0])
    points.accel[-2:] = 1600.0 * points.accel[0]


def whole_batch_reason(trajectory, manipulator):
    """The reason as one solve of all the points and midpoints gives it (the node's check before it had slices),
    in the package's one wording of a problem (errors.describe_first)."""
    times = trajectory.times
    probe = np.concatenate([times, 0.5 * (times[:-1] + times[1:])])
    motion = trajectory.sample(probe)
    with pytest.raises(MotionError) as error:
        manipulator.solve(motion.position, motion.quaternion, motion.twist, motion.accel)
    count = times.size

    def place(sample):
        if sample < count:
            return f'point {sample}', None
        return f'between points {sample - count} and {sample - count + 1} (t = {probe[sample]:.6g} s)', None
    return describe_first(error.value.problems, place)


@pytest.mark.parametrize('edit', [_lift(3), _lift(STEP + 17), _fast(STEP + 5), _overshoot],
                         ids=['stroke at point 3', 'stroke past the first slice', 'twist past the first slice',
                              'between the last points'])
def test_the_check_in_slices_gives_the_reason_of_one_batch(edit):
    params = load_parameter_file(CONFIG / 'up_spr_spu.yaml')
    params['limbs.l1.stroke'] = [0.5, 1.5]
    manipulator = Manipulator.from_parameters(params)
    points = long_points(STEP + 40, edit)
    trajectory = Trajectory(points.times, points.position, points.quaternion, points.twist, points.accel)
    expected = whole_batch_reason(trajectory, manipulator)
    with pytest.raises(ValueError) as refused:
        checked_trajectory(points, manipulator, 'improved', lambda: None)
    assert str(refused.value) == expected


def test_a_trajectory_that_ends_in_the_past_is_refused_as_joint_trajectory_controller_does():
    received, tolerance = 100_000_000_000, 100_000_000     # ns: the receipt, stamp_tolerance 0.1 s
    assert ends_in_the_past(0, 5.0, received, tolerance) is None                        # zero: start on receipt
    assert ends_in_the_past(received - 1_000_000_000, 2.0, received, tolerance) is None  # began 1 s ago, 1 s to go
    assert ends_in_the_past(received - 60_000_000, 0.0, received, tolerance) is None     # 0.06 s old: within it
    assert ends_in_the_past(received - 150_000_000, 0.0, received, tolerance) == (
        'the trajectory ends in the past: header.stamp 99.850000000 s + its last time_from_start 0 s is 0.15 s '
        'before its receipt (stamp_tolerance 0.1 s); stamp it with the current time, or 0 to start it on receipt')
    assert 'header.stamp -2147483648.000000000 s' in ends_in_the_past(-2 ** 31 * 1_000_000_000, 10.0, received,
                                                                     tolerance)


def test_the_intake_refuses_a_stale_message_before_checking_it(paper):
    node = Node(paper)
    stale = paper_trajectory_message(rate_hz=10.0)
    stale.header.stamp.sec = 1                      # ends at 11 s; the clock says 123 s
    accepted, rejected, _ = run(node, Messages([serialize_message(stale)]), lambda a, r: r)
    assert accepted == [] and rejected[0].startswith('the trajectory ends in the past: header.stamp 1.000000000 s')


def test_a_points_own_implausible_value_is_reported_at_that_point_not_where_it_overflows(paper):
    """A finite but huge angular velocity in point 1 overflows the interpolation of segment 0 (NaN already at
    point 0's time): the raw points are checked against the limits first."""
    msg = paper_trajectory_message(rate_hz=10.0)
    msg.points[1].velocities[0].angular.x = 1e300
    msg.points[4].accelerations[0].linear.z = -2e3
    points = decode_trajectory(serialize_message(msg), 'platform', 'base', 1000)
    problems = point_limit_problems(points, paper.model.bounds.motion_limits, lambda: None)
    assert [(p.sample, p.reason.split(' =')[0]) for p in problems] == [
        (1, 'the angular velocity |omega|'), (4, 'the linear acceleration |a|')]
    with pytest.raises(ValueError, match=r'^point 1: the angular velocity \|omega\| = 1e\+300 rad/s is beyond '
                                         r'limits.angular_velocity = 10 rad/s \(and 1 more problems\)$'):
        checked_trajectory(points, paper, 'improved', lambda: None)


def nice_of(thread_id):
    """The nice value of a thread of this process (/proc/self/task/<id>/stat, field 19)."""
    with open(f'/proc/self/task/{thread_id}/stat') as stat:
        return int(stat.read().rsplit(')', 1)[1].split()[16])


@pytest.mark.skipif(not hasattr(os, 'setpriority') or not os.path.exists('/proc/self/task'),
                    reason='per-thread nice values are Linux\'s')
def test_the_intake_thread_runs_at_a_lower_priority_than_the_ticks(paper):
    main = nice_of(threading.get_native_id())
    subscription = Messages([])
    intake = TrajectoryIntake(Node(paper), subscription, lambda accepted: True, lambda reason: None)
    try:
        deadline = time.monotonic() + 10.0
        while nice_of(intake._thread.native_id) == main and time.monotonic() < deadline:
            time.sleep(0.01)
        assert nice_of(intake._thread.native_id) == min(19, main + INTAKE_NICE_INCREMENT)
        assert nice_of(threading.get_native_id()) == main          # the ticks' thread keeps its own
    finally:
        intake.stop()
