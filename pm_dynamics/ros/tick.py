"""The control tick: sample the current trajectory at the tick's time, solve that one sample, publish.

The efforts published (JointState.effort, the Float64MultiArray command) are the quantity the node's effort_output
names (`efforts_of`): the rigid-body forces, the actuator forces or the motor torques of the solve.

Per tick, through the kernel's SamplePath (buffers it owns; the results and errors of Trajectory.sample_at,
Manipulator.project and Manipulator.solve): the trajectory sampled at the tick's time (for a lower-mobility mechanism
with independent_coordinates then projected onto its motion, lower_mobility: part of the sampling time), solved; the
results written into messages serialized once (efforts_cdr: their stamp and float64 arrays rewritten in place, the
bytes handed to rclpy's publish, which then converts nothing; with effort_output force and no force_limits the kernel
writes them there itself, and the SolveResult of the last sample, for the markers and diagnostics, is made only when
they ask), one publish per output; then the further outputs (`extras`: the rolling JointTrajectory of a stream, when
configured). A tick whose sample cannot be solved publishes nothing: its consumers keep the last good command. So
does a tick whose forces are beyond their force_limits under force_limit_policy reject (counted apart); under clamp
the held forces are published (counted, a WARN in the diagnostics).
"""

import time
from operator import attrgetter

import numpy as np

from ..errors import ForceLimitError, MotionError, describe_first
from ..motion.trajectory import Trajectory
from .efforts_cdr import SerializedFloat64Array, SerializedJointState

LOG_THROTTLE_S = 1.0


def efforts_of(effort_output):
    """The function of a SolveResult giving the quantity that effort_output names (model.node_settings
    EFFORT_OUTPUTS): 'force' its forces (N), 'actuator_force' (N) or 'motor_torque' (N m) those lazy properties."""
    return attrgetter('forces' if effort_output == 'force' else effort_output)


class EffortTick:
    """The tick of `node` (which holds current: Accepted or None, model, wrench, wrench_ns, the timeouts and
    replace_current()); counts failed ticks and times every tick in `stats` (diagnostics.TickStats)."""

    def __init__(self, node, efforts_pub, command_pub, stats):
        self.node, self.efforts_pub, self.command_pub, self.stats = node, efforts_pub, command_pub, stats
        # The node's clock (ROS time: simulated with use_sim_time) read through its rcl handle: 0.7 us where
        # Clock.now(), which wraps the reading in a Python Time, takes 3.3 us.
        self.clock_now, self.logger = node.get_clock().handle.get_now, node.get_logger()
        self.path = node.manipulator.sample_path()    # lower_mobility.set_up: one that projects
        self.projects = False                         # whether trajectory samples are projected
        self.efforts_of = efforts_of(node.effort_output)
        self.names = list(node.manipulator.names)
        self.joint_state = SerializedJointState(self.names)        # ~/efforts: sensor_msgs/JointState
        self.command = None if command_pub is None else SerializedFloat64Array(len(self.names), 'actuators')
        self.stamp_ns = None        # of the last efforts published
        self.failed, self.last_failure, self.published = 0, 'none', 0
        self.refused_at_limits, self.saturated, self.last_saturated = 0, 0, 'none'
        # Of the last sample published: (its row (SamplePath), model, SolveResult or None), one tuple so that the
        # thread of the diagnostics and markers reads the three of one tick.
        self.last = None
        # Efforts that are the rigid-body forces, with no force_limits to apply and no extras wanting the
        # SolveResult: the kernel writes lengths, rates and forces straight into the message (SamplePath.solve_into).
        self.straight = node.effort_output == 'force' and not node.manipulator.model.bounds.force_limited
        self.extras = ()      # further outputs after the efforts: extra(state, result, now) (joint_trajectory)
        self.first_efforts_delay, self.reported = None, None   # delay of the last accepted trajectory

    def __call__(self):
        node = self.node
        state = node.current
        if state is None:
            return
        began = time.perf_counter()
        now = self.clock_now().nanoseconds
        if state.at_rest is not None and now - state.received_ns > node.setpoint_timeout_ns:
            # A streaming set-point that is not refreshed: hold its pose at rest (unless a new one just came).
            at_rest, state = state.at_rest, node.replace_current(state, state.at_rest)
            if state.trajectory is at_rest:
                self.logger.info('set-point timed out (setpoint_timeout): holding its pose at rest')
        t = (now - state.start_ns) * 1e-9
        path = self.path
        try:       # a stream sample was projected at its receipt
            path.sample(state.trajectory, t, self.projects and isinstance(state.trajectory, Trajectory))
        except MotionError as err:
            return self._failed(began, time.perf_counter(),
                                describe_first(err.problems, lambda _: (f't = {t:.6g} s', None)))
        sampled = time.perf_counter()
        wrench = node.wrench if node.wrench is not None and now - node.wrench_ns <= node.wrench_timeout_ns else None
        message, result = self.joint_state, None
        try:
            if self.straight and not self.extras:   # lengths, rates, forces: by the kernel into the message
                path.solve_into(message.position, message.velocity, message.effort, wrench, node.model)
            else:
                result = path.solve(wrench, node.model)
                efforts = self.efforts_of(result)       # actuator_force, motor_torque: computed here, on first access
        except MotionError as err:     # ForceLimitError (policy reject) included: nothing beyond a limit goes out
            self.refused_at_limits += isinstance(err, ForceLimitError)
            return self._failed(began, sampled, describe_first(err.problems, lambda _: (f't = {t:.6g} s', None)))
        solved = time.perf_counter()
        saturated = False
        if result is not None:
            saturated = result.saturated is not None and bool(result.saturated.any())
            if saturated:                                   # policy clamp: published, held
                self._saturated(result.saturated)
            if not (np.isfinite(efforts).all() and np.isfinite(result.lengths).all()
                    and np.isfinite(result.velocities).all()):                # solve promises it: never NaN
                return self._failed(began, sampled, 'the solver returned non-finite values', solved)
            message.position[:], message.velocity[:], message.effort[:] = result.lengths, result.velocities, efforts
        joint_state = message.serialized(now)
        command = None if self.command is None else self.command.fill(message.effort)
        filled = time.perf_counter()
        self.efforts_pub.publish(joint_state)
        if command is not None:
            self.command_pub.publish(command)
        for extra in self.extras:
            extra(state, result, now)
        done = time.perf_counter()
        self.last = (path.row.copy(), node.model, result)
        self.stamp_ns = now
        self.published += 1
        if state is not self.reported:
            self.reported = state
            if state.arrival is not None:
                self.first_efforts_delay = done - state.arrival
        self.stats.add(began, sampled, solved, filled, done, saturated=saturated)

    @property
    def last_result(self):
        """The SolveResult of the last sample published (solved again on first access after a tick that went
        straight into the message), or None."""
        return self.last_sample[1]

    @property
    def last_sample(self):
        """((position (3,), quaternion (4,)), SolveResult) of the last sample published, or (None, None)."""
        last = self.last
        if last is None:
            return None, None
        row, model, result = last
        if result is None:
            result = self.path.result_of(row, model)
            if self.last is last:        # (a tick may have replaced it meanwhile: each tuple is of one sample)
                self.last = (row, model, result)
        return self.path.pose_of(row), result

    def _saturated(self, saturated):
        self.saturated += 1
        self.last_saturated = ', '.join(name for name, held in zip(self.names, saturated) if held)
        self.logger.warn(f'forces held at force_limits (force_limit_policy clamp): limbs {self.last_saturated}',
                         throttle_duration_sec=LOG_THROTTLE_S)

    def _failed(self, began, sampled, reason, solved=None):
        self.failed += 1
        self.last_failure = reason
        self.logger.error(f'no efforts this tick: {reason}', throttle_duration_sec=LOG_THROTTLE_S)
        done = time.perf_counter()
        solved = solved or done
        self.stats.add(began, sampled, solved, solved, solved, failed=True)
