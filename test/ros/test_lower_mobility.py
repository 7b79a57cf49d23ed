"""The node's projection of a lower-mobility mechanism's input (pm_dynamics.ros.lower_mobility), in this process: which
mechanisms project, stream samples at their receipt (one after another: kernels.SampleProjector, tested in
test/kernels/test_sample_path.py), and the trajectory intake's check
of projected motion (intake.checked_trajectory): cubic and linear trajectories taken, refusals naming the point or the
time between points, across slices too. Compared with Manipulator.project and complete called here."""

import numpy as np
import pytest

from pm_dynamics import Manipulator, MotionError
from pm_dynamics.model import load_parameter_file
from pm_dynamics.motion import paper_example
from pm_dynamics.motion.trajectory import STEP, Trajectory
from pm_dynamics.ros.intake import checked_trajectory
from pm_dynamics.ros.lower_mobility import StreamProjection, projects
from pm_dynamics.ros.trajectory_cdr import TrajectoryPoints

from ros_helpers import CONFIG

TOLERANCE = 0.002      # m, rad


@pytest.fixture(scope='module')
def paper():
    return Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml')


def no_pause():
    pass


def paper_points(times, kind, offset=1.0):
    """TrajectoryPoints of the paper's motion at `times`: 'linear' (poses), 'cubic' (+ twists), 'quintic' (+ accels)."""
    m = paper_example.motion(np.asarray(times) + offset)
    return TrajectoryPoints(0, np.asarray(times, dtype=float), m.position.copy(), m.quaternion,
                            None if kind == 'linear' else m.twist, m.accel if kind == 'quintic' else None)


def test_only_lower_mobility_mechanisms_with_independent_coordinates_project(paper):
    params = load_parameter_file(CONFIG / 'up_spr_spu.yaml')
    del params['independent_coordinates']
    assert projects(paper)
    assert not projects(Manipulator.from_parameters(params))                  # 3 DOF, full motion only
    assert not projects(Manipulator.from_yaml(CONFIG / 'stewart_6ups.yaml'))  # 6 DOF: every motion is one it makes


def sample(t):
    m = paper_example.motion(np.array([t]))
    return m.position[0] + [2e-4, 0.0, 0.0], m.quaternion[0], m.twist[0], m.accel[0]   # x off the motion


def test_stream_samples_are_projected_and_one_beyond_the_tolerance_is_refused_in_one_line(paper):
    projection = StreamProjection(paper, TOLERANCE)
    previous = None
    for t in (1.0, 1.01, 1.02):
        got = projection(*sample(t))
        previous = paper.project(*sample(t), TOLERANCE, previous)
        for value, name in zip(got, ('position', 'quaternion', 'twist', 'accel')):
            np.testing.assert_allclose(value, getattr(previous, name), rtol=0, atol=1e-12, err_msg=name)
    position, quaternion, twist, accel = sample(2.0)
    with pytest.raises(ValueError) as caught:
        projection(position + [0.005, 0.0, 0.0], quaternion, twist, accel)
    assert not isinstance(caught.value, MotionError)
    assert str(caught.value).startswith("the pose is 0.0052 m and ") and '\n' not in str(caught.value)
    assert str(caught.value).endswith('beyond the projection tolerance 0.002 (m, rad)')


@pytest.mark.parametrize('kind', ['linear', 'cubic', 'quintic'])
def test_trajectories_of_every_degree_are_taken_projected_as_they_were_sent(paper, kind):
    points = paper_points(np.arange(0.0, 2.0001, 0.1), kind)
    if kind != 'quintic':
        with pytest.raises(ValueError, match='not one the mechanism can make'):
            checked_trajectory(points, paper, 'improved', no_pause)
    trajectory = checked_trajectory(points, paper, 'improved', no_pause, TOLERANCE)
    assert trajectory.degree == {'linear': 1, 'cubic': 3, 'quintic': 5}[kind]
    np.testing.assert_array_equal(trajectory.position, points.position)     # interpolated as sent: the ticks project


def test_a_point_beyond_the_tolerance_is_refused_naming_it_across_slices(paper):
    count = STEP + 200
    points = paper_points(np.linspace(0.0, 8.0, count), 'cubic')
    points.position[STEP + 50, 0] += 0.01
    with pytest.raises(ValueError, match=rf"^point {STEP + 50}: the pose is 0.01 m and \S+ rad from the mechanism's "
                                         r'motion with its independent coordinates, beyond the projection tolerance '
                                         r'0.002 \(m, rad\)'):
        checked_trajectory(points, paper, 'improved', no_pause, TOLERANCE)


def test_motion_between_points_beyond_the_tolerance_is_refused_naming_where():
    """Two poses of the mechanism far apart: the straight line between them (in position and rotation vector) is
    farther from its motion halfway than a tight tolerance allows; the points themselves are on it."""
    paper = Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml')
    m = paper_example.motion(np.array([0.0, 2.5]))
    points = TrajectoryPoints(0, np.array([0.0, 1.0]), m.position, m.quaternion, None, None)
    halfway = Trajectory(points.times, points.position, points.quaternion).sample(0.5)
    distance = paper.project(halfway.position, halfway.quaternion, halfway.twist, halfway.accel, 1.0).distance.max()
    tolerance = distance / 2
    checked_trajectory(points, paper, 'improved', no_pause, 2 * distance)       # within it: taken
    with pytest.raises(ValueError, match=r"^between points 0 and 1 \(t = 0.5 s\): the pose is \S+ m and \S+ rad from "
                                         rf"the mechanism's motion .* beyond the projection tolerance {tolerance:g}"):
        checked_trajectory(points, paper, 'improved', no_pause, tolerance)
