"""The node's own parameters (pm_dynamics_node): pure data and their checks, part of the one schema every reader of
a parameter file applies (model.configuration); pm_dynamics.ros declares them with these descriptions and ranges.
Some depend on the mechanism (effort_output: its default and what it allows), so they are read with it."""

from dataclasses import dataclass
from typing import Callable

from ..errors import ConfigError
from ..tolerances import DEFAULT_PROJECTION_TOLERANCE

# What the efforts carry (the SolveResult quantity of each name: 'force' is `forces`), and its unit.
EFFORT_OUTPUTS = {'force': 'N', 'actuator_force': 'N', 'motor_torque': 'N m'}


@dataclass(frozen=True)
class Setting:
    default: object          # a value, or a function of the Mechanism giving it
    description: str
    limits: tuple = None     # (min, max), inclusive, for numbers
    choices: tuple = None    # the allowed values, for strings
    check: Callable = None   # check(value, mechanism): raises ConfigError where the mechanism does not allow value


def default_effort_output(mechanism):
    """'actuator_force' (rigid body + friction + rotor) when some limb has friction, else 'force' (rigid body)."""
    return 'actuator_force' if mechanism.has_friction else 'force'


def check_effort_output(value, mechanism):
    """motor_torque needs the limbs' screw drives."""
    if value == 'motor_torque' and not mechanism.has_transmission:
        raise ConfigError('effort_output', 'motor_torque needs a transmission on every limb '
                                           '(limbs.<name>.transmission.lead, ...) and none is configured: choose '
                                           'force or actuator_force (N)')


NODE_SETTINGS = {
    'rate_hz': Setting(500.0, 'Control tick rate (Hz): the trajectory is sampled and efforts published at this rate',
                       (1.0, 10000.0)),
    'base_frame': Setting('base', 'Frame of the trajectory poses and the wrench (header.frame_id; empty means this)'),
    'platform_joint': Setting('platform', 'The one joint name ~/trajectory messages must carry (the platform)'),
    'effort_command_topic': Setting('', 'If not empty, also publish the forces as std_msgs/Float64MultiArray on this '
                                        'topic in limbs.names order (e.g. /effort_controller/commands), RELIABLE, '
                                        'KEEP_LAST 1'),
    'wrench_timeout': Setting(0.5, 'A ~/wrench older than this (s since receipt) stops counting', (0.001, 3600.0)),
    'setpoint_timeout': Setting(0.5, 'A one-point trajectory (streaming set-point) older than this (s since receipt) '
                                     'is held at rest: its pose with zero twist and acceleration', (0.001, 3600.0)),
    'diagnostics_period': Setting(1.0, 'Period of the /diagnostics status (s)', (0.01, 3600.0)),
    'stamp_tolerance': Setting(0.1, 'A ~/trajectory whose last point (header.stamp + its time_from_start) is more than '
                                    'this (s) before its receipt is refused, as joint_trajectory_controller refuses a '
                                    'trajectory that ends in the past (a zero stamp means: start on receipt)',
                               (0.0, 3600.0)),
    'max_trajectory_points': Setting(100_000, 'Largest ~/trajectory message taken (points); a larger one is refused',
                                     (1, 1_000_000)),
    'stream_filter': Setting(10, 'Poses in the window from which a ~/pose stream\'s twist and acceleration are '
                                 'estimated (a parabola fitted by least squares; without ~/twist, ~/accel): more '
                                 'poses, less noise and more delay', (2, 50)),
    'projection_tolerance': Setting(DEFAULT_PROJECTION_TOLERANCE,
                                    'A mechanism of fewer than 6 DOF with independent_coordinates follows the motion '
                                    'of the independent coordinates of its input (trajectory points, sampled and '
                                    'streamed poses), the others completed from its joints; an input pose farther '
                                    'from that motion than this is refused (m for the platform origin and rad for '
                                    'the orientation)', (1e-9, 1.0)),
    'joint_trajectory_topic': Setting('', 'If not empty, also publish trajectory_msgs/JointTrajectory on this topic '
                                          '(e.g. /joint_trajectory_controller/joint_trajectory): lengths, rates, '
                                          'accelerations and forces of each accepted trajectory, and a rolling '
                                          'two-point one per stream sample'),
    'joint_trajectory_rate': Setting(100.0, 'Points per second of the JointTrajectory of an accepted trajectory (Hz)',
                                     (1.0, 10000.0)),
    'effort_output': Setting(default_effort_output,
                             'What effort carries on ~/efforts, effort_command_topic and joint_trajectory_topic: '
                             'force (N, the rigid-body force), actuator_force (N, force + friction + rotor inertia) '
                             'or motor_torque (N m, needs transmissions); default actuator_force when friction is '
                             'configured, else force', choices=tuple(EFFORT_OUTPUTS), check=check_effort_output),
    'thread_priority': Setting(50, 'SCHED_FIFO priority (1 .. 99) of the thread that runs the ticks, as '
                                   'ros2_control\'s controller_manager sets for its update loop; 0: the OS\'s normal '
                                   'scheduling. Where the OS refuses it (no rtprio permission) the node warns and runs '
                                   'normally scheduled', (0, 99)),
    'markers_rate': Setting(0.0, 'If above 0, publish ~/markers (visualization_msgs/MarkerArray: limbs coloured by '
                                 'their force, the platform) at this rate (Hz)', (0.0, 100.0)),
}

# Parameters rclpy itself reads from the overrides (booleans: rclpy refuses another type), and the prefixes of its
# families.
ROS_PARAMETERS = ('use_sim_time', 'start_type_description_service')
ROS_PREFIXES = ('qos_overrides.',)


def parse_node_settings(params, mechanism):
    """The node's settings from ``params`` {name: value} for ``mechanism`` (model.Mechanism), defaults filled in,
    each checked (ConfigError naming it)."""
    settings = {}
    for name, setting in NODE_SETTINGS.items():
        value = params.get(name, setting.default(mechanism) if callable(setting.default) else setting.default)
        if isinstance(setting.default, bool):
            if not isinstance(value, bool):
                raise ConfigError(name, f'must be true or false, got {value!r}')
        elif isinstance(setting.default, int):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ConfigError(name, f'must be an integer, got {value!r}')
            low, high = setting.limits
            if not low <= value <= high:
                raise ConfigError(name, f'must be in [{low}, {high}], got {value}')
        elif isinstance(setting.default, float):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(name, f'must be a number, got {value!r}')
            value = float(value)
            low, high = setting.limits
            if not low <= value <= high:
                raise ConfigError(name, f'must be in [{low:g}, {high:g}], got {value:g}')
        elif not isinstance(value, str):
            raise ConfigError(name, f'must be a string, got {value!r}')
        elif setting.choices is not None and value not in setting.choices:
            raise ConfigError(name, f'must be one of {list(setting.choices)}, got {value!r}')
        if setting.check is not None:
            setting.check(value, mechanism)
        settings[name] = value
    for name in ROS_PARAMETERS:
        if name in params and not isinstance(params[name], bool):
            raise ConfigError(name, f'must be true or false, got {params[name]!r}')
    return settings
