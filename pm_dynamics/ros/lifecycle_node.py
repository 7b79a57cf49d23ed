"""pm_dynamics_lifecycle_node: pm_dynamics_node as a managed (lifecycle) node, the same parameters, topics and code.

    pm_dynamics_lifecycle_node --ros-args --params-file config/up_spr_spu.yaml      (entry point: startup.py)
    ros2 lifecycle set /pm_dynamics configure        # then activate, deactivate, cleanup, shutdown

States (rclpy.lifecycle, the ROS 2 managed-node state machine):

- unconfigured (at start): no parameters of the mechanism declared yet, no topics.
- configure: reads and checks the whole configuration as pm_dynamics_node does at start (a bad one fails the
  transition, logged naming the parameter, and the node stays unconfigured), declares the parameters (read-only but
  ``model``, as the plain node's; a node configured again keeps them), makes the subscriptions, the intake thread,
  the timers (stopped) and the outputs as lifecycle publishers (disabled) -> inactive.
- activate: enables the publishers and starts the ticks (and diagnostics, markers) -> active. Inputs (trajectories,
  pose streams) are taken only while active; each activation starts with none (nothing is published until one
  comes), so a deactivated node never resumes a stale trajectory.
- deactivate: stops the ticks, disables the publishers, forgets the current input -> inactive.
- cleanup: releases the topics, timers and the intake thread -> unconfigured. shutdown (from any state): the same,
  -> finalized, and the process exits with status 0. Ctrl-C stops it in any state.
"""

import sys

from rclpy.exceptions import InvalidParameterTypeException
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn

from ..errors import ConfigError
from ..model import DEFAULT_NODE_NAME
from .arguments import node_arguments
from .entities import Entities
from .node import DynamicsNode


class DynamicsLifecycleNode(DynamicsNode, LifecycleNode):
    """DynamicsNode whose start and stop are the lifecycle transitions."""

    def __init__(self, node_name=DEFAULT_NODE_NAME, arguments=None, **kwargs):
        """As DynamicsNode's, but nothing starts before configure (not DynamicsNode.__init__: LifecycleNode's)."""
        self._refused = None
        try:
            LifecycleNode.__init__(self, node_name, **kwargs)
        except InvalidParameterTypeException as err:   # use_sim_time ... of a wrong type: configure words it
            self._refused = err
        if arguments is None:
            arguments = node_arguments(sys.argv, kwargs.get('cli_args'), kwargs.get('use_global_arguments', True))
        self.arguments = arguments
        self.active, self.entities, self.finalized = False, None, False
        self.get_logger().info('unconfigured: waiting for the configure transition')

    def on_configure(self, state):
        try:
            self.start_dynamics(Entities(self, self.create_lifecycle_publisher, self.destroy_lifecycle_publisher))
        except (ConfigError, InvalidParameterTypeException) as err:
            self.get_logger().error(f'configure failed: bad configuration: {err}')
            return TransitionCallbackReturn.FAILURE
        for timer in self.entities.timers:
            timer.cancel()
        return super().on_configure(state)

    def on_activate(self, state):
        result = super().on_activate(state)          # the lifecycle publishers first
        with self._replacing:
            self.current, self.active = None, True
        self.stats.restart()            # a new start: the rate is not measured across the inactive time
        for timer in self.entities.timers:
            timer.reset()
        self.get_logger().info('active: ticking once a trajectory or a pose stream comes')
        return result

    def on_deactivate(self, state):
        for timer in self.entities.timers:
            timer.cancel()
        with self._replacing:
            self.current, self.active = None, False
        self.get_logger().info('inactive: no ticks, no outputs; inputs are ignored')
        return super().on_deactivate(state)

    def on_cleanup(self, state):
        self.active = False
        self.stop_dynamics()
        return super().on_cleanup(state)

    def on_shutdown(self, state):
        self.active = False
        self.stop_dynamics()
        self.finalized = True
        return super().on_shutdown(state)

    def on_error(self, state):
        self.active = False
        self.stop_dynamics()
        return TransitionCallbackReturn.SUCCESS     # -> unconfigured
