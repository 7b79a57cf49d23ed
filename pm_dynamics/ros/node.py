"""pm_dynamics_node: feedforward actuator forces every control tick, from platform trajectories.

    pm_dynamics_node --ros-args --params-file config/up_spr_spu.yaml      (entry point: startup.py)

Subscribes ``~/trajectory`` (trajectory_msgs/MultiDOFJointTrajectory, one joint: the platform), the pose streams
``~/pose``, ``~/twist``, ``~/accel`` (streams.py), ``~/wrench`` (geometry_msgs/WrenchStamped, optional external
load at the platform origin, base frame) and ``~/joint_states`` (measured lengths: ``~/measured_pose``,
``~/measured_twist``, measured_pose.py). A lower-mobility mechanism's input is projected onto its motion
(lower_mobility.py). Every tick samples the current input (the latest trajectory or stream sample) at its time,
solves that one sample (Manipulator.solve) and publishes ``~/efforts`` (sensor_msgs/JointState: lengths, length
rates, and as effort what effort_output names: forces, actuator forces or motor torques), optionally the
same efforts as std_msgs/Float64MultiArray (effort_command_topic), JointTrajectory for
joint_trajectory_controller (joint_trajectory.py), ``~/markers`` (markers.py), and ``/diagnostics`` (tick.py,
diagnostics.py). Every topic's QoS can be overridden (qos.py). lifecycle_node.py is the managed variant.

The thread that spins the node runs the ticks under SCHED_FIFO at thread_priority where the OS allows it
(scheduling.py); the other work is done on threads normally scheduled below it. Trajectory messages are checked whole
on a thread of their own (intake.py) before one replaces the current trajectory between two ticks; one that fails is
rejected (throttled log, diagnostics) and the current one goes on. The diagnostics and the markers are composed and
published on another (background.py). A tick whose sample cannot be solved publishes nothing. Nothing is published
before the first input.
"""

import sys
import threading

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from trajectory_msgs.msg import JointTrajectory, MultiDOFJointTrajectory
from visualization_msgs.msg import MarkerArray

from ..errors import ConfigError
from ..model import DEFAULT_NODE_NAME, MODELS
from ..model.node_settings import EFFORT_OUTPUTS
from . import conversions, lower_mobility, qos, scheduling
from .arguments import node_arguments
from .background import BackgroundWork
from .diagnostics import TickStats, diagnostics
from .entities import Entities
from .graph import SameNameWatch
from .intake import SWITCH_INTERVAL_S, Accepted, TrajectoryIntake
from .joint_trajectory import ActuatorTrajectories
from .markers import MechanismMarkers
from .measured_pose import MeasuredPose
from .parameters import configure_node, declare
from .serialized_subscription import SerializedSubscription
from .streams import PoseStreams, is_stream, takes_over
from .tick import LOG_THROTTLE_S, EffortTick

INPUTS = ('trajectory', 'wrench', 'pose', 'twist', 'accel', 'joint_states')


class DynamicsNode(Node):
    """The node; raises ConfigError from the constructor when its configuration is bad."""

    def __init__(self, node_name=DEFAULT_NODE_NAME, arguments=None, **kwargs):
        """``arguments``: the RosArguments its overrides came from (default: sys.argv and kwargs' cli_args)."""
        self._refused = None
        try:
            super().__init__(node_name, **kwargs)
        except InvalidParameterTypeException as err:   # use_sim_time ... of a wrong type: the schema words it
            self._refused = err
        if arguments is None:
            arguments = node_arguments(sys.argv, kwargs.get('cli_args'), kwargs.get('use_global_arguments', True))
        self.arguments = arguments
        self.active = True                   # the lifecycle node takes inputs only while active
        self.start_dynamics()

    def start_dynamics(self, entities=None):
        """Read and check the configuration, declare the parameters (once), make the publishers (through `entities`:
        plain ones by default), subscriptions, timers and the intake thread. Raises ConfigError naming the
        parameter (logged, fatal), having released what it made."""
        self.entities = entities or Entities(self)
        self.manipulator, settings, values = configure_node(self, self.arguments)
        if self._refused is not None:
            raise self._refused
        if not self.has_parameter('model'):          # a lifecycle node configured again keeps its parameters
            declare(self, values, self.manipulator, settings)
            self.add_on_set_parameters_callback(self._on_set_parameters)
        try:
            self._start(settings)
        except ConfigError as err:                  # a QoS override rclpy refused
            self.get_logger().fatal(f'bad configuration: {err}')
            self.stop_dynamics()
            raise
        self.get_logger().info(
            f'{len(self.manipulator.names)} actuators {list(self.manipulator.names)}, model {self.model}, '
            f'{self.rate_hz:g} Hz ({self.tick_scheduling}), efforts {self.effort_output} '
            f'({EFFORT_OUTPUTS[self.effort_output]}); waiting for '
            f'{self.intake.subscription.topic_name} or '
            f'{self.streams.subscriptions[0].topic_name}')
        for name in qos.unused_overrides(self):
            self.get_logger().warn(f'{name}: ignored: no publisher or subscription of this node has it (they take '
                                   'qos_overrides.<topic>.publisher|subscription.history|depth|reliability|durability'
                                   ', <topic> as resolved, after remapping)')

    def _start(self, settings):
        self.model = self.get_parameter('model').value
        self.base_frame, self.joint = settings['base_frame'], settings['platform_joint']
        self.max_points = settings['max_trajectory_points']
        self.wrench_timeout_ns = int(settings['wrench_timeout'] * 1e9)
        self.setpoint_timeout_ns = int(settings['setpoint_timeout'] * 1e9)
        self.stamp_tolerance_ns = int(settings['stamp_tolerance'] * 1e9)
        self.rate_hz = settings['rate_hz']
        self.effort_output = settings['effort_output']     # what the efforts carry (tick.efforts_of)
        # This thread spins the node (the lifecycle node's configure is one of its callbacks): before the timers, so
        # that the executor's timers thread, made from it when it first spins one, takes the same (scheduling.py).
        self.tick_scheduling, refusal = scheduling.use_fifo(settings['thread_priority'])
        if refusal is not None:
            self.get_logger().warn(f'thread_priority: {refusal}; the ticks run normally scheduled')

        self.current = None               # Accepted: replaced whole by the intake, read once per tick
        self._replacing = threading.Lock()
        self.wrench, self.wrench_ns = None, 0
        self.accepted, self.rejected = 0, dict.fromkeys(INPUTS, 0)
        self.last_rejection = 'none'
        self.stats = TickStats()
        made, topic = self.entities, settings['effort_command_topic']
        self.tick = EffortTick(self, made.publisher(JointState, '~/efforts', qos.depth_qos()),
                               made.publisher(Float64MultiArray, topic, qos.command_qos()) if topic else None,
                               self.stats)
        self.diagnostics_pub = made.publisher(DiagnosticArray, '/diagnostics', qos.depth_qos())
        topic = settings['joint_trajectory_topic']
        self.joint_trajectories = ActuatorTrajectories(self, made.publisher(JointTrajectory, topic, qos.depth_qos()),
                                                       settings['joint_trajectory_rate']) if topic else None
        if self.joint_trajectories is not None:
            self.tick.extras = (self.joint_trajectories.after_tick,)
        made.subscription(WrenchStamped, '~/wrench', self._on_wrench, qos.depth_qos())
        self.streams = PoseStreams(self, made, settings['stream_filter'], self._accept)
        lower_mobility.set_up(self, settings['projection_tolerance'])
        self.measured = MeasuredPose(self, made, lambda reason: self._reject('joint_states', reason))
        self.markers = None
        if settings['markers_rate'] > 0.0:
            self.markers = MechanismMarkers(self, made.publisher(MarkerArray, '~/markers', qos.depth_qos(1)),
                                            self.tick, settings['markers_rate'])
        # The reports are composed off the ticks' thread (background.py); it stops before their publishers go.
        reports = made.own(BackgroundWork(self.get_logger()))
        # A plain function: the EventsExecutor inspects a timer callback's signature at every call (~4 us for a
        # function, ~10 us for a callable object).
        made.timer(1.0 / self.rate_hz, lambda: self.tick())
        made.timer(settings['diagnostics_period'], lambda: reports.submit(self._publish_diagnostics))
        if self.markers is not None:
            made.timer(1.0 / settings['markers_rate'], lambda: reports.submit(self.markers.publish))
        self.same_name = SameNameWatch(self)
        made.keep(self.same_name.timer, self.destroy_timer)
        # The intake computes on another thread of this interpreter: let the ticks in within a fraction of a ms.
        sys.setswitchinterval(min(sys.getswitchinterval(), SWITCH_INTERVAL_S))
        trajectory_qos = qos.overridden_subscription_qos(self, '~/trajectory', qos.depth_qos())
        self.intake = made.own(TrajectoryIntake(
            self, SerializedSubscription(self, MultiDOFJointTrajectory, '~/trajectory', trajectory_qos),
            self._accept, lambda reason: self._reject('trajectory', reason),
            self.joint_trajectories.for_trajectory if self.joint_trajectories is not None else None))

    def stop_dynamics(self):
        """Release what start_dynamics made, the intake thread first (it publishes): the lifecycle node's cleanup,
        destroy_node."""
        if getattr(self, 'entities', None) is not None:
            self.entities.destroy()
        self.current = None

    def destroy_node(self):
        self.stop_dynamics()
        super().destroy_node()

    # -- parameters ------------------------------------------------------------------------------

    def _on_set_parameters(self, parameters):
        """Only ``model`` may change (rclpy refuses the read-only ones before this is called)."""
        for parameter in parameters:
            if parameter.name == 'model' and parameter.value not in MODELS:
                return SetParametersResult(successful=False,
                                           reason=f'model must be one of {list(MODELS)}, got {parameter.value!r}')
        for parameter in parameters:
            if parameter.name == 'model':
                self.model = parameter.value
                self.get_logger().info(f'model is now {self.model}')
        return SetParametersResult(successful=True)

    # -- inputs ----------------------------------------------------------------------------------

    def _accept(self, accepted):
        """From the intake thread (a trajectory) or a stream callback (a stream sample): the ticks use `accepted`
        from their next one on if it is the latest input (streams.takes_over); True then."""
        with self._replacing:
            if not self.active:
                self.get_logger().info('inactive: an input message is ignored', throttle_duration_sec=LOG_THROTTLE_S)
                return False
            if not takes_over(self.current, accepted, self.get_logger()):
                return False
            self.current = accepted
            self.accepted += not is_stream(accepted)
        return True

    def replace_current(self, old, trajectory):
        """From a tick: hold `old`'s start and receipt with another trajectory, unless the intake has replaced
        `old` meanwhile; returns the current one."""
        with self._replacing:
            if self.current is old:
                self.current = Accepted(trajectory, old.start_ns, old.received_ns)
            return self.current

    def _reject(self, topic, reason):
        self.rejected[topic] += 1
        self.last_rejection = f'{topic}: {reason}'
        self.get_logger().warn(f'rejected a {topic} message: {reason}', throttle_duration_sec=LOG_THROTTLE_S)

    def _on_wrench(self, msg):
        try:
            self.wrench = conversions.wrench(msg, self.base_frame, self.manipulator.model.bounds.motion_limits)
        except ValueError as err:
            self._reject('wrench', str(err))
            return
        self.wrench_ns = self.get_clock().now().nanoseconds

    def _publish_diagnostics(self):
        """On the reports' thread: the window of ticks since the last report, published."""
        self.diagnostics_pub.publish(diagnostics(self, self.tick, self.stats.take_window(), self.get_clock().now()))
