"""pm_dynamics_lifecycle_node (its own process, real rclpy) driven through its lifecycle services, as
``ros2 lifecycle set`` drives it: configure, activate, deactivate, cleanup, shutdown; efforts (and measured poses)
only while active, equal to Manipulator.solve; a bad configuration fails the configure transition and names the parameter."""

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from lifecycle_msgs.msg import Transition
from geometry_msgs.msg import PoseStamped
from lifecycle_msgs.srv import ChangeState, GetState
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import MultiDOFJointTrajectory

from pm_dynamics import Manipulator
from pm_dynamics.motion import paper_example
from pm_dynamics.ros.conversions import time_ns, trajectory_message

from ros_helpers import CONFIG, Client, check_tick_scheduling, diagnostic_values, node_process, unique_domain_id


class Lifecycle:
    """The node's lifecycle services, called from the test client."""

    def __init__(self, client, name='pm_dynamics'):
        self.client = client
        self.change = client.node.create_client(ChangeState, f'/{name}/change_state')
        self.get = client.node.create_client(GetState, f'/{name}/get_state')
        for service in (self.change, self.get):       # the node is up
            client.spin_until(service.service_is_ready, 15.0, service.srv_name)

    def state(self):
        return self.client.call(self.get, GetState.Request(), resend_after=5.0).current_state.label

    def set(self, transition):     # (not idempotent: never sent twice)
        return self.client.call(self.change, ChangeState.Request(transition=Transition(id=transition))).success


def set_point(client, k):
    """A one-point trajectory at the paper's motion at t = k (held at rest) and its forces."""
    motion = paper_example.motion(np.array([float(k)]))
    msg = trajectory_message([0.0], motion.position, motion.quaternion)
    forces = client.manipulator.solve(motion.position[0], motion.quaternion[0], np.zeros(6), np.zeros(6)).forces
    return msg, forces


def measured_lengths(client, k):
    """~/joint_states with the lengths of the paper's pose at t = k."""
    motion = paper_example.motion(np.array([float(k)]))
    lengths = client.manipulator.solve(motion.position[0], motion.quaternion[0], np.zeros(6), np.zeros(6)).lengths
    return JointState(name=list(client.manipulator.names), position=lengths.tolist())


def test_the_transitions_start_and_stop_the_node():
    domain = unique_domain_id()
    with node_process(domain, executable='pm_dynamics_lifecycle_node', ros_args=['-p', 'rate_hz:=200.0']) as node, \
            Client(domain) as client:
        client.manipulator = Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml')
        efforts = client.record(JointState, '/pm_dynamics/efforts')
        publisher = client.node.create_publisher(MultiDOFJointTrajectory, '/pm_dynamics/trajectory', 10)
        measured = client.record(PoseStamped, '/pm_dynamics/measured_pose')
        diagnostics = client.record(DiagnosticArray, '/diagnostics')
        joint_states = client.node.create_publisher(JointState, '/pm_dynamics/joint_states', 10)
        lifecycle = Lifecycle(client)
        assert lifecycle.state() == 'unconfigured'
        assert not client.node.get_publishers_info_by_topic('/pm_dynamics/efforts')

        assert lifecycle.set(Transition.TRANSITION_CONFIGURE) and lifecycle.state() == 'inactive'
        client.spin_until(lambda: publisher.get_subscription_count() > 0, 10.0, 'the trajectory subscription')
        names = {n for n, _ in client.node.get_topic_names_and_types()}
        assert {'/pm_dynamics/efforts', '/pm_dynamics/trajectory', '/pm_dynamics/pose'} <= names
        msg, _ = set_point(client, 1)
        publisher.publish(msg)                      # inactive: ignored, nothing published
        client.spin_until(lambda: joint_states.get_subscription_count() > 0, 10.0, 'the joint_states subscription')
        joint_states.publish(measured_lengths(client, 1))
        client.spin_for(0.5)
        assert not efforts and not measured
        assert 'inactive: an input message is ignored' in node.output()

        assert lifecycle.set(Transition.TRANSITION_ACTIVATE) and lifecycle.state() == 'active'
        client.spin_for(0.3)
        assert not efforts, 'an activation starts with no input'
        msg, forces = set_point(client, 2)
        publisher.publish(msg)
        client.spin_until(lambda: len(efforts) >= 20, 10.0, 'efforts')
        joint_states.publish(measured_lengths(client, 2))
        client.spin_until(lambda: measured, 10.0, 'the measured pose while active')
        np.testing.assert_allclose([m.effort for _, m in efforts[-10:]], np.tile(forces, (10, 1)), rtol=0, atol=1e-9)
        # configure ran on the thread that spins the node: it and the executor's timers thread run the ticks.
        seen = len(diagnostics)
        client.spin_until(lambda: len(diagnostics) > seen, 10.0, 'diagnostics while active')
        check_tick_scheduling(node.process.pid, diagnostic_values(diagnostics[-1][1])['tick thread scheduling'],
                              node.output())

        assert lifecycle.set(Transition.TRANSITION_DEACTIVATE) and lifecycle.state() == 'inactive'
        stopped = client.now_ns()
        client.spin_for(0.5)
        assert all(time_ns(m.header.stamp) < stopped for _, m in efforts)

        assert lifecycle.set(Transition.TRANSITION_ACTIVATE)
        client.spin_for(0.3)
        assert all(time_ns(m.header.stamp) < stopped for _, m in efforts), 'the old set-point resumed'
        msg, forces = set_point(client, 3)
        publisher.publish(msg)
        client.spin_until(lambda: time_ns(efforts[-1][1].header.stamp) > stopped and
                          np.allclose(efforts[-1][1].effort, forces, rtol=0, atol=1e-9), 10.0, 'the new efforts')

        assert lifecycle.set(Transition.TRANSITION_DEACTIVATE)
        assert lifecycle.set(Transition.TRANSITION_CLEANUP) and lifecycle.state() == 'unconfigured'
        client.spin_until(lambda: not client.node.get_publishers_info_by_topic('/pm_dynamics/efforts'), 10.0,
                          'the efforts publisher gone')
        assert lifecycle.set(Transition.TRANSITION_CONFIGURE) and lifecycle.state() == 'inactive'   # again
        assert lifecycle.set(Transition.TRANSITION_ACTIVATE)
        publisher.publish(set_point(client, 4)[0])
        count = len(efforts)
        client.spin_until(lambda: len(efforts) > count + 5, 10.0, 'efforts after a second configure')
        seen = len(diagnostics)
        client.spin_until(lambda: len(diagnostics) > seen, 10.0, 'diagnostics after a second configure')
        check_tick_scheduling(node.process.pid, diagnostic_values(diagnostics[-1][1])['tick thread scheduling'],
                              node.output())

        assert lifecycle.set(Transition.TRANSITION_ACTIVE_SHUTDOWN)
        assert node.wait(timeout=10.0) == 0, node.output()       # finalized: the process ends
        assert 'Traceback' not in node.output()


def test_a_bad_configuration_fails_the_configure_transition():
    domain = unique_domain_id()
    with node_process(domain, executable='pm_dynamics_lifecycle_node', ros_args=['-p', 'rate_hz:=0.0']) as node, \
            Client(domain) as client:
        lifecycle = Lifecycle(client)
        assert not lifecycle.set(Transition.TRANSITION_CONFIGURE)
        assert lifecycle.state() == 'unconfigured'
        assert 'configure failed: bad configuration: rate_hz: must be in [1, 10000], got 0' in node.output()
        assert lifecycle.set(Transition.TRANSITION_UNCONFIGURED_SHUTDOWN)
        assert node.wait(timeout=10.0) == 0


@pytest.mark.parametrize('transitions', [(), (Transition.TRANSITION_CONFIGURE,),
                                         (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE)],
                         ids=['unconfigured', 'inactive', 'active'])
def test_ctrl_c_right_after_a_transition_stops_it_cleanly(transitions):
    """Ctrl-C the moment a transition has made the node's entities (while the executor takes them in): exit status
    0, no traceback, no abort (rclpy's own SIGINT handler, shutting the context down under that update, made the
    EventsExecutor abort the process about once in twenty; spinning.init stops the spin instead)."""
    for _ in range(3):
        domain = unique_domain_id()
        with node_process(domain, executable='pm_dynamics_lifecycle_node') as node, Client(domain) as client:
            lifecycle = Lifecycle(client)
            for transition in transitions:
                assert lifecycle.set(transition)
            assert node.stop() == 0, node.output()
            assert 'Traceback' not in node.output() and 'Destroying callback manager' not in node.output()
