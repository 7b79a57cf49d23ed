"""The node's trajectory intake, on a thread of its own so that a long message never stalls the ticks.

Per message: take it serialized (pm_dynamics.ros.serialized_subscription: without the interpreter lock), decode it
(trajectory_cdr), refuse it if it ends in the past (stamp_tolerance) or if a point's own values are beyond the
plausibility limits (limits.*), build the Trajectory and solve its points and the interpolated motion halfway between
them (what the ticks will sample), in slices of STEP points (a lower-mobility mechanism's projected first:
lower_mobility); then hand the checked trajectory to the ticks in one
reference assignment (`on_accept`). Between slices it gives the interpreter to the ticks (the node lowers
sys.setswitchinterval, so the ticks get it within a fraction of a millisecond even mid-slice) and looks for a newer
message: the latest message wins, the one being checked is dropped (and said so in the log).
"""

import threading
import time
from dataclasses import dataclass, replace

import numpy as np

from ..errors import MotionError, describe_first
from ..motion.trajectory import STEP, Trajectory
from ..solver import checks
from . import lower_mobility
from .scheduling import run_below_the_ticks
from .trajectory_cdr import decode_trajectory

# While the intake computes, a tick waits for the interpreter at most about this long (Python's default: 5 ms);
# longer than a tick's compute, so that the intake does not take the interpreter back in the middle of a tick.
SWITCH_INTERVAL_S = 0.0005


@dataclass(frozen=True)
class Accepted:
    """A checked trajectory as the ticks use it: start and receipt (ns, node clock), arrival (perf_counter at
    its take; None once reported) and, for a set-point with rates, the same pose at rest (setpoint_timeout)."""

    trajectory: Trajectory
    start_ns: int
    received_ns: int
    arrival: float = None
    at_rest: Trajectory = None


class Superseded(Exception):
    """A newer message arrived while one was being checked (`message`: its bytes)."""

    def __init__(self, message):
        super().__init__('superseded')
        self.message = message


class _Stopping(Exception):
    pass


def ends_in_the_past(stamp_ns, last_time, received_ns, tolerance_ns):
    """Why a trajectory stamped ``stamp_ns`` (its start; 0: on receipt) whose last point is at ``last_time`` (s from
    the start) cannot be taken at ``received_ns`` (ns, the node's clock): it ended more than ``tolerance_ns`` ago;
    else None. joint_trajectory_controller's rule (it refuses a trajectory that ends in the past), with a tolerance
    for the time a message takes to arrive."""
    if stamp_ns == 0:
        return None
    end_ns = stamp_ns + round(last_time * 1e9)
    if end_ns >= received_ns - tolerance_ns:
        return None
    sec, nanosec = divmod(stamp_ns, 1_000_000_000)
    return (f'the trajectory ends in the past: header.stamp {sec}.{nanosec:09d} s + its last time_from_start '
            f'{last_time:.9g} s is {(received_ns - end_ns) * 1e-9:.6g} s before its receipt (stamp_tolerance '
            f'{tolerance_ns * 1e-9:g} s); stamp it with the current time, or 0 to start it on receipt')


def point_limit_problems(points, limits, pause):
    """The points' own values beyond the plausibility limits (CheckBounds.motion_limits (7,)), checked before any
    interpolation: a huge value in point k (interpolated with its neighbours, it may overflow and poison them) is
    reported as point k's. Sample numbers are point numbers."""
    count, problems = points.times.size, []
    for lo in range(0, count, STEP):
        pause()
        rows = slice(lo, min(lo + STEP, count))
        vectors = np.zeros((rows.stop - lo, 7, 3))
        vectors[:, 0] = points.position[rows]
        for data, at in ((points.twist, 1), (points.accel, 3)):
            if data is not None:
                vectors[:, at:at + 2] = data[rows].reshape(-1, 2, 3)
        with np.errstate(all='ignore'):
            problems += checks.limit_problems(vectors, limits, np.arange(lo, rows.stop))
    return problems


def checked_trajectory(points, manipulator, model, pause, projection_tolerance=None):
    """The Trajectory of decoded points once their values are within the plausibility limits and the points and the
    motion halfway between them solve (in slices of STEP samples, `pause()` between them); raises ValueError with
    the reason otherwise. With ``projection_tolerance`` (m, rad; a lower-mobility mechanism's, lower_mobility), that
    motion is projected before it is solved, and refused where it is farther from its projection than the
    tolerance."""
    problems = point_limit_problems(points, manipulator.model.bounds.motion_limits, pause)
    if problems:
        raise ValueError(describe_first(problems, lambda k: (f'point {k}', None)))
    trajectory = Trajectory(points.times, points.position, points.quaternion, points.twist, points.accel,
                            pause=pause)
    times = trajectory.times
    count = times.size
    probe = np.concatenate([times, 0.5 * (times[:-1] + times[1:])])

    def place(sample):
        if sample < count:
            return f'point {sample}', None
        return f'between points {sample - count} and {sample - count + 1} (t = {probe[sample]:.6g} s)', None
    problems, guesses = [], [None, None]
    for lo in range(0, probe.size, STEP):
        pause()
        motion = trajectory.sample(probe[lo:lo + STEP])
        if projection_tolerance is not None:
            try:
                motion = lower_mobility.projected_probe(motion, lo, count, manipulator, projection_tolerance, guesses)
            except MotionError as err:        # beyond the tolerance: refused at once
                raise ValueError(describe_first(err.problems, place)) from None
        try:
            manipulator.solve(motion.position, motion.quaternion, motion.twist, motion.accel, model=model)
        except MotionError as err:        # its problems in sample order, numbered within the slice
            problems += [replace(problem, sample=problem.sample + lo) for problem in err.problems]
    if not problems:
        return trajectory
    reason = describe_first(problems, place)
    mechanism = manipulator.mechanism
    if mechanism.constrained and trajectory.degree < 5 and 'mechanism can make' in reason:
        reason += ('; this mechanism has fewer than 6 DOF, so motion interpolated from poses (or poses and '
                   'velocities) is in general not one it can make: send velocities and accelerations'
                   + ('' if mechanism.independent_coordinates else ', or configure independent_coordinates (the '
                      'node then projects its input onto the mechanism\'s motion)'))
    raise ValueError(reason)


class TrajectoryIntake:
    """The intake thread of `node` (which has manipulator, model, joint, base_frame, max_points, stamp_tolerance_ns,
    projection_tolerance (None: not projected), get_clock(), get_logger()): accepted trajectories go to
    on_accept(Accepted) (True if the ticks took it), reasons for refusing one to on_reject(str); then, if given,
    after_accept(Accepted, pause) does the trajectory's further work on this thread (pause() between slices: a newer
    message interrupts it)."""

    def __init__(self, node, subscription, on_accept, on_reject, after_accept=None):
        self.node, self.subscription = node, subscription
        self.on_accept, self.on_reject, self.after_accept = on_accept, on_reject, after_accept
        self.superseded = 0
        self._stopping = False
        self._thread = threading.Thread(target=self._run, name='trajectory intake', daemon=True)
        self._thread.start()

    def stop(self, timeout=5.0):
        self._stopping = True
        self.subscription.arrived.set()
        self._thread.join(timeout)

    def destroy(self):
        """Stop the thread, then close its subscription."""
        self.stop()
        self.subscription.close()

    def _run(self):
        run_below_the_ticks()
        message = None
        while not self._stopping:
            try:
                if message is None:
                    self.subscription.arrived.wait(0.25)
                    self.subscription.arrived.clear()
                    message = self._latest(self.subscription.take())
                else:
                    message = self._take_in(message)
            except _Stopping:
                return
            except Exception as err:      # the take itself failed (rcl): say so, keep going
                message = None
                self.node.get_logger().error(f'trajectory intake: {err}', throttle_duration_sec=1.0)

    def _latest(self, message):
        """`message` or, if more are waiting, the newest of them (the others are dropped, said in the log)."""
        dropped = 0
        while message is not None and (newer := self.subscription.take()) is not None:
            message, dropped = newer, dropped + 1
        if dropped:
            self.superseded += dropped
            self.node.get_logger().info(f'dropped {dropped} trajectory message{"s" if dropped > 1 else ""} '
                                        'superseded before being checked: the latest wins')
        return message

    def _pause(self):
        """Between slices: stop, or give up this message for a newer one."""
        if self._stopping:
            raise _Stopping
        if self.subscription.arrived.is_set():
            self.subscription.arrived.clear()
            newer = self.subscription.take()
            if newer is not None:
                raise Superseded(newer)

    def _take_in(self, message):
        """Check one message and hand it over or refuse it; returns a newer message that superseded it, or None."""
        node = self.node
        arrival, received = time.perf_counter(), node.get_clock().now().nanoseconds
        try:
            points = decode_trajectory(message, node.joint, node.base_frame, node.max_points, self._pause)
            stale = ends_in_the_past(points.stamp_ns, points.times[-1], received, node.stamp_tolerance_ns)
            if stale is not None:
                raise ValueError(stale)
            trajectory = checked_trajectory(points, node.manipulator, node.model, self._pause,
                                            node.projection_tolerance)
        except Superseded as newer:
            self.superseded += 1
            node.get_logger().info('a newer trajectory message arrived while one was being checked: the latest '
                                   'wins, the older one is dropped')
            return self._latest(newer.message)
        except ValueError as err:          # MotionError included: checked_trajectory words it
            self.on_reject(str(err))
            return None
        except _Stopping:
            raise
        except Exception as err:           # a bug must not end the intake: say it, count it as a rejection
            self.on_reject(f'the intake failed on this message: {err!r}')
            return None
        at_rest = None
        if trajectory.times.size == 1 and trajectory.twist is not None:
            at_rest = Trajectory(trajectory.times, trajectory.position, trajectory.quaternion)
        start = points.stamp_ns or received     # zero stamp: start on receipt
        accepted = Accepted(trajectory, start, received, arrival, at_rest)
        if self.on_accept(accepted) and self.after_accept is not None:
            try:
                self.after_accept(accepted, self._pause)
            except Superseded as newer:
                self.superseded += 1
                node.get_logger().info('a newer trajectory message arrived: it replaces the one just accepted '
                                       'before its further outputs were done')
                return self._latest(newer.message)
        return None
