"""A control tick's path (kernels.SamplePath, SampleProjector), on both backends: one sample at a time, its results
those of Trajectory.sample, Manipulator.project and Manipulator.solve called on their own (the independent
reference: the numpy pipeline and pose solver, the vectorized sampling); its refusals worded as theirs; a projection
continued from the last good sample, retried from home_pose after a jump; buffers that never leak into a result."""

import numpy as np
import pytest

import motions
from pm_dynamics import ConfigError, Manipulator, MotionError
from pm_dynamics.errors import ForceLimitError
from pm_dynamics.kernels import available
from pm_dynamics.model import load_parameter_file
from pm_dynamics.motion import paper_example
from pm_dynamics.motion.trajectory import Trajectory
from motions import relative_error

BACKENDS = ['numpy'] + (['compiled'] if available else [])
TOLERANCE = 0.002      # m, rad


def paper_trajectory(kind='quintic', offset=0.0):
    """The paper's motion at 100 Hz over 2 s: poses, + twists ('cubic'), + accels ('quintic'); `offset` (m) added
    to x, which takes a cubic one further off the mechanism's motion."""
    t = np.arange(201) / 100.0
    m = paper_example.motion(t + 1.0)
    return Trajectory(t, m.position + [offset, 0.0, 0.0], m.quaternion, None if kind == 'linear' else m.twist,
                      m.accel if kind == 'quintic' else None)


def reference_sample(trajectory, t):
    """Trajectory.sample (numpy) of one time: (position, quaternion, twist, accel) (N = 1 rows removed)."""
    m = trajectory.sample(np.array([t]))
    return m.position[0], m.quaternion[0], m.twist[0], m.accel[0]


def stewart(backend):
    """(the 6-UPS on `backend`, on numpy (the reference), a 2 s trajectory of its test motion, a SamplePath)."""
    manipulator = Manipulator.from_yaml(motions.STEWART_CONFIG, backend=backend)
    m = motions.stewart(np.arange(101) / 50.0)
    return (manipulator, Manipulator.from_yaml(motions.STEWART_CONFIG, backend='numpy'),
            Trajectory(m.t, m.position, m.quaternion, m.twist, m.accel), manipulator.sample_path())


@pytest.fixture(scope='module', params=BACKENDS)
def paper(request):
    return Manipulator.from_yaml(motions.PAPER_CONFIG, backend=request.param)


@pytest.mark.parametrize('kind', ['linear', 'cubic', 'quintic'])
def test_ticks_along_a_projected_trajectory_are_project_then_solve(paper, kind):
    reference = Manipulator.from_yaml(motions.PAPER_CONFIG, backend='numpy')
    trajectory = paper_trajectory(kind)
    path, last = paper.sample_path(TOLERANCE), None
    for t in np.arange(-0.05, 2.1, 0.00731):      # before, along and after the points, ~7 ticks per segment
        path.sample(trajectory, float(t), project=True)
        result = path.solve(model='classical' if t > 1.0 else 'improved')
        last = reference.project(*reference_sample(trajectory, t), TOLERANCE, last)
        expected = reference.solve(last.position, last.quaternion, last.twist, last.accel,
                                   model='classical' if t > 1.0 else 'improved')
        for name in ('position', 'quaternion', 'twist', 'accel'):
            np.testing.assert_allclose(path.motion[('position', 'quaternion', 'twist', 'accel').index(name)],
                                       getattr(last, name), rtol=0, atol=1e-9, err_msg=name)
        for name in ('lengths', 'velocities', 'accelerations', 'forces', 'limb_omega', 'limb_epsilon'):
            assert relative_error(getattr(result, name), getattr(expected, name)) < 1e-8, name


@pytest.mark.parametrize('backend', BACKENDS)
def test_ticks_of_a_six_dof_mechanism_are_sample_then_solve(backend):
    manipulator, reference, trajectory, path = stewart(backend)
    wrench = np.array([10.0, -20.0, 5.0, 1.0, 2.0, -3.0])
    for t in np.arange(-0.1, 2.2, 0.0173):
        path.sample(trajectory, float(t))
        result = path.solve(wrench if t > 1.0 else None)
        expected = reference.solve(*reference_sample(trajectory, t), wrench if t > 1.0 else None)
        for name in ('lengths', 'velocities', 'accelerations', 'forces', 'limb_omega', 'limb_epsilon'):
            assert relative_error(getattr(result, name), getattr(expected, name)) < 1e-13, name
        assert relative_error(result.breakdown.gravity, expected.breakdown.gravity) < 1e-13


@pytest.mark.parametrize('backend', BACKENDS)
def test_a_result_keeps_its_numbers_when_the_path_solves_the_next_sample(backend):
    manipulator, _, trajectory, path = stewart(backend)
    path.sample(trajectory, 0.5)
    first = path.solve()
    kept = first.forces.copy(), first.lengths.copy(), first.condition
    path.sample(trajectory, 1.5)
    path.solve()
    np.testing.assert_array_equal(first.forces, kept[0])
    np.testing.assert_array_equal(first.lengths, kept[1])
    assert first.condition == manipulator.solve(*reference_sample(trajectory, 0.5)).condition


class Stream:
    """A stream sample as the node's ticks have it: sample_at gives it whatever t."""

    def __init__(self, sample):
        self.sample = sample

    def sample_at(self, t):
        return self.sample


@pytest.mark.parametrize('backend', BACKENDS)
def test_a_sample_that_cannot_be_solved_is_refused_with_solves_words(backend):
    manipulator = Manipulator.from_yaml(motions.STEWART_CONFIG, backend=backend)
    m = motions.stewart(np.array([0.3]))
    position = m.position[0] + [0.0, 0.0, 0.6]                  # beyond the strokes
    sample = (tuple(position), tuple(m.quaternion[0]), tuple(m.twist[0]), tuple(m.accel[0]))
    with pytest.raises(MotionError) as expected:
        manipulator.solve(*sample)
    path = manipulator.sample_path()
    path.sample(Stream(sample), 0.0)
    with pytest.raises(MotionError) as caught:
        path.solve()
    assert str(caught.value) == str(expected.value) and 'stroke' in str(caught.value)
    path.sample(Stream((tuple(m.position[0]),) + sample[1:]), 0.0)      # and the next good one solves
    assert relative_error(path.solve().forces, manipulator.solve(m.position[0], *sample[1:]).forces) < 1e-13


def test_forces_beyond_their_limits_are_refused_or_held_as_solve_does():
    m = motions.stewart(np.array([0.3]))
    sample = (m.position[0], m.quaternion[0], m.twist[0], m.accel[0])
    forces = Manipulator.from_yaml(motions.STEWART_CONFIG).solve(*sample).forces
    params = load_parameter_file(motions.STEWART_CONFIG)
    limit = float(np.abs(forces).max()) * 0.5
    params.update({f'limbs.leg{i}.force_limits': [-limit, limit] for i in range(1, 7)})
    for backend in BACKENDS:
        for policy in ('reject', 'clamp'):
            params['force_limit_policy'] = policy
            manipulator = Manipulator.from_parameters(params, backend)
            path = manipulator.sample_path()
            path.sample(Stream(sample), 0.0)
            if policy == 'reject':
                with pytest.raises(ForceLimitError) as expected:
                    manipulator.solve(*sample)
                with pytest.raises(ForceLimitError) as caught:
                    path.solve()
                assert str(caught.value) == str(expected.value)
            else:
                result, expected = path.solve(), manipulator.solve(*sample)
                np.testing.assert_array_equal(result.saturated, expected.saturated)
                assert result.saturated.any()
                np.testing.assert_allclose(result.forces, expected.forces, rtol=1e-13)


def test_a_projection_beyond_the_tolerance_is_refused_with_projects_words_and_the_next_goes_on(paper):
    trajectory = paper_trajectory('cubic')
    path = paper.sample_path(TOLERANCE)
    path.sample(trajectory, 0.5, project=True)
    far = paper_trajectory('cubic', offset=0.01)
    with pytest.raises(MotionError) as expected:
        paper.project(*reference_sample(far, 0.51), TOLERANCE)          # from home_pose
    with pytest.raises(MotionError) as caught:
        path.sample(far, 0.51, project=True)
    assert str(caught.value) == str(expected.value) and 'beyond the projection tolerance' in str(caught.value)
    path.sample(trajectory, 0.52, project=True)     # continued from the last good sample: the same as from it
    previous = paper.project(*reference_sample(trajectory, 0.5), TOLERANCE)
    expected = paper.project(*reference_sample(trajectory, 0.52), TOLERANCE, previous)
    np.testing.assert_allclose(path.motion[0], expected.position, rtol=0, atol=1e-12)


def test_a_jump_is_projected_from_home_pose(paper):
    trajectory = paper_trajectory('quintic')
    path = paper.sample_path(TOLERANCE)
    path.sample(trajectory, 0.1, project=True)
    path.sample(trajectory, 1.9, project=True)         # far from the last sample: retried from home
    expected = paper.project(*reference_sample(trajectory, 1.9), TOLERANCE)
    for got, name in zip(path.motion, ('position', 'quaternion', 'twist', 'accel')):
        np.testing.assert_allclose(got, getattr(expected, name), rtol=0, atol=1e-9, err_msg=name)


def test_projecting_needs_a_tolerance_and_independent_coordinates():
    manipulator = Manipulator.from_yaml(motions.STEWART_CONFIG)
    with pytest.raises(ValueError, match='projects nothing'):
        manipulator.sample_path().sample(Stream(((0.0,) * 3, (0.0, 0.0, 0.0, 1.0), (0.0,) * 6, (0.0,) * 6)), 0.0,
                                         project=True)
    params = load_parameter_file(motions.PAPER_CONFIG)
    del params['independent_coordinates']
    with pytest.raises(ConfigError, match='independent_coordinates'):
        Manipulator.from_parameters(params).sample_path(TOLERANCE)


@pytest.mark.parametrize('backend', BACKENDS)
def test_solve_into_writes_solves_lengths_rates_and_forces_into_the_given_arrays(backend):
    manipulator, reference, trajectory, path = stewart(backend)
    message = bytearray(3 * 8 * 6 + 12)      # three float64 arrays at odd offsets of one buffer, as in a message
    arrays = [np.frombuffer(message, '<f8', 6, 4 + 52 * k) for k in range(3)]
    for t in np.arange(0.0, 2.0, 0.0371):
        path.sample(trajectory, float(t))
        path.solve_into(*arrays, model='classical')
        expected = reference.solve(*reference_sample(trajectory, t), model='classical')
        for got, name in zip(arrays, ('lengths', 'velocities', 'forces')):
            assert relative_error(got, getattr(expected, name)) < 1e-13, name
        result = path.result_of(path.row.copy(), 'classical')       # the whole result of that sample, again
        np.testing.assert_array_equal(result.forces, arrays[2])
        np.testing.assert_array_equal(np.concatenate(path.pose_of(path.row)), np.concatenate(path.motion[:2]))
    position, quaternion, twist, accel = reference_sample(trajectory, 0.3)
    far = (tuple(position + [0.0, 0.0, 0.6]), tuple(quaternion), tuple(twist), tuple(accel))   # beyond the strokes
    with pytest.raises(MotionError) as expected:
        manipulator.solve(*far)
    path.sample(Stream(far), 0.0)
    with pytest.raises(MotionError) as caught:
        path.solve_into(*arrays)
    assert str(caught.value) == str(expected.value)


def test_solve_into_refuses_a_mechanism_with_force_limits():
    params = load_parameter_file(motions.STEWART_CONFIG)
    params.update({f'limbs.leg{i}.force_limits': [-1000.0, 1000.0] for i in range(1, 7)})
    path = Manipulator.from_parameters(params).sample_path()
    with pytest.raises(ValueError, match='force_limits'):
        path.solve_into(np.zeros(6), np.zeros(6), np.zeros(6))


@pytest.mark.parametrize('backend', BACKENDS)
def test_a_wrench_loads_only_the_samples_it_is_given_for(backend):
    manipulator, reference, trajectory, path = stewart(backend)
    wrench = np.array([0.0, 0.0, -500.0, 3.0, 0.0, 0.0])
    outputs = [np.empty(6) for _ in range(3)]
    for k, t in enumerate((0.2, 0.3, 0.4, 0.5, 0.6)):      # none, loaded, loaded, none, none; both calls
        loaded = wrench if k in (1, 2) else None
        path.sample(trajectory, t)
        if k % 2:
            path.solve_into(*outputs, wrench=loaded)
            forces = outputs[2]
        else:
            forces = path.solve(loaded).forces
        expected = reference.solve(*reference_sample(trajectory, t), loaded).forces
        assert relative_error(forces, expected) < 1e-13, k
