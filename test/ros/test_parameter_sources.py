"""One parameter file, one verdict (issue 8): the same mutated files through the library (Manipulator.from_yaml), the
command line (`pm-dynamics solve`) and the node (pm_dynamics_node, a real process): all three accept the file, or all
three refuse it with the library's message (the parameter's name and the reason). Accepted files start a node whose
first line says what the library read (actuators, model, rate); shared parameters outside the schema are warned
about by the command line and the node alike."""

import subprocess
import sys
import textwrap
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from pm_dynamics import ConfigError, Manipulator
from pm_dynamics.model.configuration import ignored_message
from pm_dynamics.ros.arguments import ros_arguments
from pm_dynamics.ros.parameter_sources import node_parameters

from ros_helpers import CONFIG, installed_executable, node_process, unique_domain_id

BASE = (CONFIG / 'up_spr_spu.yaml').read_text()
INPUT = ('t,x,y,z,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz\n'
         '0.0,-0.2027100355086725,0.0,1.0,0.0,-0.09983341664682815,0.0,0.9950041652780258,'
         '0,0,0,0,0,0,0,0,0,0,0,0\n')
STARTED = 'waiting for /'
PARALLEL = 4


def replaced(old, new, count=1):
    def edit(text):
        assert old in text, old
        return text.replace(old, new, count)
    return edit


def added(lines, after='  ros__parameters:\n'):
    """`lines` (YAML at the level of the node's parameters) right after `after`."""
    return replaced(after, after + textwrap.indent(textwrap.dedent(lines), '    '))


def shared(lines, own_first=False):
    """A /** section with `lines` before (or after) the node's own section."""
    section = '/**:\n  ros__parameters:\n' + textwrap.indent(textwrap.dedent(lines), '    ')
    return lambda text: text + section if own_first else section + text


def as_bytes(edit, old, new):
    return lambda text: edit(text).encode().replace(old, new, 1)


def unchanged(text):
    return text


def both(*edits):
    def edit(text):
        for one in edits:
            text = one(text)
        return text
    return edit


# A screw drive on each of the three limbs (issue 11), for effort_output: motor_torque.
with_drives = replaced('        cylinder: {mass: 13.23',
                       '        transmission: {lead: 0.005, gear_ratio: 2.0, efficiency: 0.9, rotor_inertia: 1.0e-4}\n'
                       '        cylinder: {mass: 13.23', count=3)


# name: (edit of the shipped file's text, the node's ROS arguments, the node name the library and the CLI read)
CASES = {
    'as shipped': (unchanged, [], None),
    'misspelt top-level name': (added('modle: classical\n'), [], None),
    'misspelt gravity': (added('gravty: [0.0, 0.0, -1.62]\n'), [], None),
    'misspelt platform key': (replaced('      mass: 26.05', '      mas: 26.05'), [], None),
    'misspelt limb key': (replaced('        base_axis: [1.0, 0.0, 0.0]\n',
                                   '        base_axis: [1.0, 0.0, 0.0]\n        strok: [0.5, 1.5]\n'), [], None),
    'float 18e0': (replaced('mass: 26.05', 'mass: 18e0'), [], None),
    'underscore 1_000': (replaced('mass: 26.05', 'mass: 1_000'), [], None),
    'overflowing 1e999': (replaced('mass: 26.05', 'mass: 1e999'), [], None),
    'infinite .inf': (replaced('mass: 26.05', 'mass: .inf'), [], None),
    'quoted number': (replaced('mass: 26.05', 'mass: "26.05"'), [], None),
    'mixed integer and float list': (replaced('gravity: [0.0, 0.0, -9.81]', 'gravity: [0, 0.0, -9.81]'), [], None),
    'empty value': (replaced('mass: 26.05 ', 'mass: '), [], None),
    'alias': (replaced('com: [0.0, 0.0, 0.0]', 'com: &origin [0.0, 0.0, 0.0]\n      free: *origin'), [], None),
    'list of lists': (replaced('home_pose: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]', 'home_pose: [[0.0, 0.0], [1.0]]'), [],
                      None),
    'empty file': (lambda text: '', [], None),
    'comments only': (lambda text: '# nothing here\n', [], None),
    "another node's section only": (replaced('pm_dynamics:\n', 'other_node:\n'), [], None),
    'renamed node, no section for it': (unchanged, ['-r', '__node:=hexapod'], 'hexapod'),
    'renamed node with its section': (replaced('pm_dynamics:\n', 'hexapod:\n'), ['-r', '__node:=hexapod'],
                                      'hexapod'),
    'namespaced node, section by full name': (replaced('pm_dynamics:\n', '/lab/pm_dynamics:\n'),
                                              ['-r', '__ns:=/lab'], '/lab/pm_dynamics'),
    'bad rate_hz': (added('rate_hz: 0.0\n'), [], None),
    'integer rate_hz': (added('rate_hz: 250\n'), [], None),
    'float max_trajectory_points': (added('max_trajectory_points: 1000.0\n'), [], None),
    'hexadecimal max_trajectory_points': (added('max_trajectory_points: 0x400\n'), [], None),
    'negative stamp_tolerance': (added('stamp_tolerance: -1.0\n'), [], None),
    'projection_tolerance': (added('projection_tolerance: 0.05\n'), [], None),
    'zero projection_tolerance': (added('projection_tolerance: 0.0\n'), [], None),
    'use_sim_time not a boolean': (added('use_sim_time: 5\n'), [], None),
    'not UTF-8 in a value': (as_bytes(replaced('model: improved', 'model: improvedX'), b'X', b'\xe9'), [], None),
    'not UTF-8 in a comment': (as_bytes(unchanged, b'# improved', b'# \xff improved'), [], None),
    'shared /** with robot_description': (shared('robot_description: "<robot name=\'x\'/>"\ncontroller.gain: 2.0\n'
                                                 'use_sim_time: false\n'), [], None),
    'shared /** with a misspelt platform key': (shared('platform:\n  mas: 3.0\n'), [], None),
    'shared /** after the own section overrides it': (shared('model: classical\n', own_first=True), [], None),
    'everything in /**': (replaced('pm_dynamics:\n', '/**:\n'), [], None),
    'empty names': (replaced('names: [l1, l2, l3]', 'names: []'), [], None),
    'boolean as yes': (replaced('allow_nonphysical_inertia: true', 'allow_nonphysical_inertia: yes'), [], None),
    'boolean quoted': (replaced('allow_nonphysical_inertia: true', 'allow_nonphysical_inertia: "true"'), [], None),
    'unknown force_limit_policy': (added('force_limit_policy: clampp\n'), [], None),
    'negative limit': (added('limits:\n  velocity: -1.0\n'), [], None),
    'misspelt limit': (added('limits:\n  veloctiy: 5.0\n'), [], None),
    'effort_output motor_torque without transmissions': (added('effort_output: motor_torque\n'), [], None),
    'effort_output motor_torque with transmissions': (both(with_drives, added('effort_output: motor_torque\n')), [],
                                                      None),
    'effort_output actuator_force without friction': (added('effort_output: actuator_force\n'), [], None),
    'unknown effort_output': (added('effort_output: torque\n'), [], None),
    'unknown model': (replaced('model: improved', 'model: bogus'), [], None),
    'top level a list': (lambda text: '- pm_dynamics\n', [], None),
    'section without ros__parameters': (replaced('  ros__parameters:\n', '  parameters:\n'), [], None),
    'not YAML': (replaced('[0.0, 0.0, -9.81]', '[0.0, 0.0, -9.81'), [], None),
}


def write(tmp_path, name):
    edit = CASES[name][0]
    content = edit(BASE)
    path = tmp_path / (name.replace(' ', '_').replace('/', '').replace("'", '') + '.yaml')
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def library_verdict(path, node_name):
    try:
        return Manipulator.from_yaml(path, node_name=node_name or 'pm_dynamics'), None
    except ConfigError as err:
        return None, str(err)


def cli_verdict(path, node_name, tmp_path):
    samples = tmp_path / f'{path.stem}.csv'
    samples.write_text(INPUT)
    command = [installed_executable('pm-dynamics'), 'solve', '--params', path, '--input', samples, '--output', tmp_path / f'{path.stem}.out.csv']
    if node_name:
        command += ['--node-name', node_name]
    done = subprocess.run(list(map(str, command)), capture_output=True, text=True, timeout=60)
    return done.returncode, done.stderr


def node_verdict(path, ros_args):
    """(exit status, output, whether it started): stopped with SIGINT once started."""
    with node_process(unique_domain_id(), params_file=path, ros_args=ros_args) as node:
        deadline = time.monotonic() + 60.0
        while node.running() and STARTED not in node.output() and time.monotonic() < deadline:
            time.sleep(0.05)
        started = STARTED in node.output()
        return node.stop(), node.output(), started


@pytest.fixture(scope='module')
def verdicts(tmp_path_factory):
    """{case: (library's (manipulator, message), the CLI's (status, stderr), the node's (status, output, started))},
    the node processes PARALLEL at a time."""
    tmp_path = tmp_path_factory.mktemp('verdicts')
    paths = {name: write(tmp_path, name) for name in CASES}

    def one(name):
        _, ros_args, node_name = CASES[name]
        path = paths[name]
        return name, (library_verdict(path, node_name), cli_verdict(path, node_name, tmp_path),
                      node_verdict(path, ros_args))
    with ThreadPoolExecutor(PARALLEL) as pool:
        return dict(pool.map(one, CASES))


def start_line(manipulator):
    """The node's first line (node.py) as the library's reading of the file makes it."""
    settings = manipulator.configuration.settings
    return (f'{len(manipulator.names)} actuators {list(manipulator.names)}, model {manipulator.mechanism.model}, '
            f'{settings["rate_hz"]:g} Hz')


@pytest.mark.parametrize('name', CASES)
def test_the_library_the_command_line_and_the_node_give_one_verdict(verdicts, name):
    (manipulator, message), (cli_status, cli_error), (node_status, node_output, started) = verdicts[name]
    assert 'Traceback' not in cli_error + node_output, cli_error + node_output
    if manipulator is None:
        assert cli_status == 1 and message in cli_error, (message, cli_error)
        assert node_status == 1 and not started and message in node_output, (message, node_output)
    else:
        assert cli_status == 0, cli_error
        assert node_status == 0 and started, node_output
        assert start_line(manipulator) in node_output, node_output
        ignored = manipulator.configuration.ignored
        if ignored:
            assert ignored_message(ignored) in cli_error and ignored_message(ignored) in node_output
        else:
            assert 'ignored' not in cli_error + node_output


def test_the_cases_cover_both_verdicts(verdicts):
    accepted = [name for name, ((manipulator, _), _, _) in verdicts.items() if manipulator is not None]
    assert 8 <= len(accepted) <= len(CASES) - 25, accepted


@pytest.mark.parametrize('name, expected', [
    ('misspelt top-level name', 'modle: unknown parameter'),
    ('underscore 1_000', "platform.mass: must be a number, got '1_000'"),
    ('mixed integer and float list', 'gravity: mixes float and integer values in one list'),
    ('empty file', 'the file is empty'),
    ("another node's section only", "no section for node 'pm_dynamics' (nor /**): the file has sections for "
                                    "'other_node'"),
    ('renamed node, no section for it', "no section for node 'hexapod' (nor /**): the file has sections for "
                                        "'pm_dynamics'"),
    ('empty names', 'limbs.names: must be a non-empty list of actuator names, got []'),
    ('not UTF-8 in a value', 'not UTF-8 text'),
    ('use_sim_time not a boolean', 'use_sim_time: must be true or false, got 5'),
    ('effort_output motor_torque without transmissions', 'effort_output: motor_torque needs a transmission on every '
                                                         'limb (limbs.<name>.transmission.lead, ...) and none is '
                                                         'configured'),
    ('unknown effort_output', "effort_output: must be one of ['force', 'actuator_force', 'motor_torque'], got "
                              "'torque'"),
    ('zero projection_tolerance', 'projection_tolerance: must be in [1e-09, 1], got 0'),
])
def test_the_messages_say_what_is_wrong(verdicts, name, expected):
    """The issue's cases, worded as it asks (not `platform.mass: missing`, not `got None`, not rcl's line_num)."""
    (_, message), _, (_, node_output, _) = verdicts[name]
    assert expected in message and expected in node_output


def test_rcl_refusals_and_missing_sections_are_said_so_by_the_node(verdicts):
    _, _, (_, output, _) = verdicts['mixed integer and float list']
    assert 'pm_dynamics_node: cannot start: ' in output and '(rcl: ' in output
    _, _, (_, output, _) = verdicts['renamed node, no section for it']
    assert 'bad configuration: no parameters for node /hexapod: ' in output


def test_the_node_says_what_its_efforts_carry(verdicts):
    """effort_output as the library read it (its default from the mechanism: the shipped file has no friction)."""
    for name, output in (('as shipped', 'force (N)'), ('effort_output motor_torque with transmissions',
                                                        'motor_torque (N m)'),
                         ('effort_output actuator_force without friction', 'actuator_force (N)')):
        (manipulator, _), _, (_, node_output, _) = verdicts[name]
        assert manipulator.configuration.settings['effort_output'] == output.split()[0]
        assert f'), efforts {output}; waiting for' in node_output, node_output      # after the rate's scheduling


def test_a_shared_parameter_after_the_own_section_wins_as_in_rclpy(verdicts):
    (manipulator, _), _, (_, output, _) = verdicts['shared /** after the own section overrides it']
    assert manipulator.mechanism.model == 'classical' and 'model classical' in output


def test_several_params_files_are_read_in_order(tmp_path):
    """A shared file (robot_description, a gravity) and the node's own file after it, then a -p rule: the node
    takes what rcl merges, warns about the shared extra and refuses a misspelt name in any of its own sources."""
    common = tmp_path / 'common.yaml'
    common.write_text('/**:\n  ros__parameters:\n    robot_description: "<robot/>"\n    gravity: [0.0, 0.0, -1.62]\n')
    own = tmp_path / 'own.yaml'
    own.write_text(BASE.replace('    gravity: [0.0, 0.0, -9.81]      # m/s^2, base frame\n', ''))
    other = tmp_path / 'other.yaml'
    other.write_text('someone_else:\n  ros__parameters:\n    gain: 3.0\n')
    args = ['--params-file', own, '--params-file', other, '-p', 'rate_hz:=250.0']
    status, output, started = node_verdict(common, args)
    assert status == 0 and started, output
    assert ignored_message(('robot_description',)) in output and 'model improved, 250 Hz' in output
    status, output, started = node_verdict(common, args + ['-p', 'rate_hs:=250.0'])
    assert status == 1 and 'bad configuration: rate_hs: unknown parameter' in output
    status, output, started = node_verdict(other, ['--params-file', common])
    assert status == 1 and 'platform.mass: missing (required)' in output    # /** gives it something: not "no section"


def test_the_node_parameters_name_the_shared_ones_and_fill_in_what_rcl_left_unset(tmp_path):
    """parameter_sources.node_parameters on rclpy-like overrides: a shared name given again by -p is the node's own;
    an override rcl left unset (None: an empty list) takes the file's value."""
    common = tmp_path / 'common.yaml'
    common.write_text('/**:\n  ros__parameters:\n    robot_description: x\n    rate_hz: 100.0\n')
    own = tmp_path / 'own.yaml'
    own.write_text('pm_dynamics:\n  ros__parameters:\n    limbs:\n      names: []\n')
    arguments = ros_arguments(['node', '--ros-args', '--params-file', str(common), '--params-file', str(own),
                               '-p', 'rate_hz:=200.0'])
    overrides = {'robot_description': 'x', 'rate_hz': 200.0, 'limbs.names': None}
    found = node_parameters(overrides, arguments, '/pm_dynamics')
    assert found.values == {'robot_description': 'x', 'rate_hz': 200.0, 'limbs.names': []}
    assert found.shared == {'robot_description'}
    with pytest.raises(ConfigError, match=r"^no parameters for node /arm: .*own.yaml: no section for node 'arm'"):
        node_parameters({}, ros_arguments(['node', '--ros-args', '--params-file', str(own)]), '/arm')
