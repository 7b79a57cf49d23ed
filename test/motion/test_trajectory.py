"""Trajectory sampling: checked against finite differences of its own samples, the points it passes through and
the paper's analytic motion (pm_dynamics.paper_example), never against numbers it printed once."""

import numpy as np
import pytest

from pm_dynamics.kernels.sample_path import trajectory_sampler
from pm_dynamics.motion import paper_example
from pm_dynamics.motion.so3 import exp_so3, log_so3, matrix_to_quaternion, quaternion_to_matrix
from pm_dynamics.motion.so3 import left_jacobian_coefficients
from pm_dynamics.motion.trajectory import STEP, Trajectory

DEGREES = {'quintic': (True, True), 'cubic': (True, False), 'linear': (False, False)}


def random_points(count=5, seed=0):
    """Points with large rotations between them (up to ~2 rad) and non-trivial twists and accelerations."""
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.3, 1.0, count)) - 0.2
    R = [np.eye(3)]
    for _ in range(count - 1):
        R.append(exp_so3(rng.uniform(-1.1, 1.1, 3)) @ R[-1])
    quaternion = matrix_to_quaternion(np.array(R))
    quaternion[1::2] *= -1.0          # the sign of a quaternion must not matter
    return (times, rng.normal(0.0, 0.3, (count, 3)), quaternion, rng.normal(0.0, 1.0, (count, 6)),
            rng.normal(0.0, 3.0, (count, 6)))


def build(degree, points):
    times, position, quaternion, twist, accel = points
    with_twist, with_accel = DEGREES[degree]
    return Trajectory(times, position, quaternion, twist if with_twist else None, accel if with_accel else None)


def rotations(motion):
    return quaternion_to_matrix(motion.quaternion)


def interior_times(trajectory, per_segment=7):
    """Times strictly inside the segments, away from the knots where rates may jump."""
    s = np.linspace(0.05, 0.95, per_segment)
    t0, t1 = trajectory.times[:-1, None], trajectory.times[1:, None]
    return (t0 + s * (t1 - t0)).ravel()


@pytest.mark.parametrize('degree', DEGREES)
def test_twist_and_accel_are_the_derivatives_of_the_sampled_motion(degree):
    trajectory = build(degree, random_points())
    t, h = interior_times(trajectory), 1e-5
    now, ahead, behind = trajectory.sample(t), trajectory.sample(t + h), trajectory.sample(t - h)
    # Central differences: truncation error h^2 |y'''| / 6 ~ 1e-9 here, rounding ~ 1e-16 / h ~ 1e-11.
    velocity = (ahead.position - behind.position) / (2 * h)
    omega = log_so3(rotations(ahead) @ np.swapaxes(rotations(behind), -1, -2)) / (2 * h)
    np.testing.assert_allclose(now.twist, np.concatenate([velocity, omega], -1), atol=1e-7)
    np.testing.assert_allclose(now.accel, (ahead.twist - behind.twist) / (2 * h), atol=1e-7)
    if degree == 'linear':
        np.testing.assert_allclose(now.accel, 0.0, atol=1e-12)


@pytest.mark.parametrize('degree', DEGREES)
def test_passes_through_the_points_from_both_sides(degree):
    points = random_points()
    times, position, quaternion, twist, accel = points
    trajectory = build(degree, points)
    with_twist, with_accel = DEGREES[degree]
    for side, t in (('right', times), ('left', times[1:] - 1e-10)):
        index = slice(None) if side == 'right' else slice(1, None)
        motion = trajectory.sample(t)
        np.testing.assert_allclose(motion.position, position[index], atol=1e-9)
        np.testing.assert_allclose(rotations(motion), quaternion_to_matrix(quaternion[index]), atol=1e-9)
        if with_twist:
            np.testing.assert_allclose(motion.twist, twist[index], atol=1e-8)
        if with_accel:
            np.testing.assert_allclose(motion.accel, accel[index], atol=1e-7)


def test_holds_the_first_and_last_pose_at_rest_outside_the_points():
    points = random_points()
    times, position, quaternion = points[:3]
    trajectory = build('quintic', points)
    motion = trajectory.sample([times[0] - 5.0, times[0] - 1e-9, times[-1] + 1e-9, times[-1] + 100.0])
    np.testing.assert_allclose(motion.position, position[[0, 0, -1, -1]], atol=1e-12)
    np.testing.assert_allclose(rotations(motion), quaternion_to_matrix(quaternion[[0, 0, -1, -1]]), atol=1e-12)
    assert np.all(motion.twist == 0.0) and np.all(motion.accel == 0.0)


def test_one_point_is_a_set_point_with_its_own_twist_and_accel():
    times, position, quaternion, twist, accel = (value[:1] for value in random_points())
    t = [-3.0, times[0], 50.0]
    motion = Trajectory(times, position, (1.0 + 1e-4) * quaternion, twist, accel).sample(t)
    np.testing.assert_allclose(motion.position, np.repeat(position, 3, 0))
    np.testing.assert_allclose(motion.quaternion, np.repeat(quaternion, 3, 0), atol=1e-15)
    np.testing.assert_array_equal(motion.twist, np.repeat(twist, 3, 0))
    np.testing.assert_array_equal(motion.accel, np.repeat(accel, 3, 0))
    bare = Trajectory(times, position, quaternion).sample(t)
    assert np.all(bare.twist == 0.0) and np.all(bare.accel == 0.0)


def test_orientation_follows_the_geodesic_between_two_poses():
    """Poses only: constant angular velocity about the fixed axis, as slerp (a component-wise blend is not)."""
    axis, angle, duration = np.array([1.0, 2.0, -2.0]) / 3.0, 2.5, 2.0
    R0 = exp_so3(np.array([0.3, -0.2, 0.1]))
    R1 = exp_so3(angle * axis) @ R0
    trajectory = Trajectory([0.0, duration], np.zeros((2, 3)), matrix_to_quaternion(np.array([R0, R1])))
    s = np.linspace(0.0, 1.0, 9)
    motion = trajectory.sample(s * duration)
    np.testing.assert_allclose(rotations(motion), exp_so3(s[:, None] * angle * axis) @ R0, atol=1e-12)
    np.testing.assert_allclose(motion.twist[:, 3:], np.tile(angle / duration * axis, (9, 1)), atol=1e-12)


@pytest.mark.parametrize('degree, rate_hz, bounds', [('quintic', 100.0, (1e-12, 1e-10, 1e-8)),
                                                     ('cubic', 100.0, (1e-10, 1e-8, 1e-5))])
def test_dense_points_of_the_paper_trajectory_reproduce_it(degree, rate_hz, bounds):
    """Hermite interpolation error at spacing h: quintic y - y_exact <= h^6 max|y^(6)| / 46080 (~1e-18 here),
    its first and second derivatives O(h^5), O(h^4) (~1e-13); rounding of y amplified by 1/h^2 adds ~1e-11 to the
    accelerations. Cubic: O(h^4), O(h^3), O(h^2) * max|y^(4)| ~ 1e-12, 1e-9, 1e-6. A wrong end condition would give
    errors of the size of the motion's rates (0.01 .. 0.1)."""
    t = paper_example.sample_times(rate_hz)
    exact = paper_example.motion(t)
    trajectory = build(degree, (t, exact.position, exact.quaternion, exact.twist, exact.accel))
    t_fine = np.linspace(0.0, paper_example.DURATION, 4001) + 0.00123
    t_fine = t_fine[t_fine <= paper_example.DURATION]
    motion, expected = trajectory.sample(t_fine), paper_example.motion(t_fine)
    pose_bound, twist_bound, accel_bound = bounds
    np.testing.assert_allclose(motion.position, expected.position, atol=pose_bound)
    np.testing.assert_allclose(rotations(motion), rotations(expected), atol=pose_bound)
    np.testing.assert_allclose(motion.twist, expected.twist, atol=twist_bound)
    np.testing.assert_allclose(motion.accel, expected.accel, atol=accel_bound)


def test_one_sample_at_a_time_equals_the_vectorized_samples():
    trajectory = build('quintic', random_points())
    t = np.concatenate([[trajectory.start - 1.0], interior_times(trajectory, 3), [trajectory.end + 1.0]])
    batch = trajectory.sample(t)
    for i, ti in enumerate(t):
        one = trajectory.sample(ti)
        for field in ('position', 'quaternion', 'twist', 'accel'):
            np.testing.assert_allclose(getattr(one, field)[0], getattr(batch, field)[i], atol=1e-15)


def test_left_jacobian_coefficients_match_their_closed_forms_across_the_series_switch():
    theta = np.array([1e-6, 1e-3, 0.05, 0.2, 0.4999, 0.5001, 1.0, 3.0])
    t = np.longdouble(theta)     # the closed forms in extended precision, free of the float64 cancellation
    s, c = np.sin(t), np.cos(t)
    expected = np.stack([(1 - c) / t ** 2, (t - s) / t ** 3, s / t ** 3 - 2 * (1 - c) / t ** 4,
                         (1 - c) / t ** 4 - 3 * (t - s) / t ** 5], -1)
    big = theta >= 0.05          # below, even long double cancels too much
    np.testing.assert_allclose(left_jacobian_coefficients(theta)[big], np.float64(expected[big]), rtol=1e-12)
    np.testing.assert_allclose(left_jacobian_coefficients(theta)[~big], [[1 / 2, 1 / 6, -1 / 12, -1 / 60]] * 2,
                               rtol=1e-4)


@pytest.mark.parametrize('change, message', [
    (lambda p: {**p, 'times': [0.0, 0.5, 0.5]}, "point 2: time_from_start 0.5 s is not after point 1's 0.5 s"),
    (lambda p: {**p, 'times': [0.0, 0.7, 0.6]}, "point 2: time_from_start 0.6 s is not after point 1's 0.7 s"),
    (lambda p: {**p, 'twist': None}, 'accelerations need velocities too'),
    (lambda p: {**p, 'quaternion': np.array([[0, 0, 0, 1.0], [0, 0, 0, 0], [0, 0, 0, 1]])},
     r'point 1: quaternion \[0.0, 0.0, 0.0, 0.0\] has norm 0, not 1'),
    (lambda p: {**p, 'quaternion': np.array([[0, 0, 0, 1.0], [0, 0, 0, 1], [0, 0, 0, 1.01]])},
     r'point 2: quaternion \[0.0, 0.0, 0.0, 1.01\] has norm 1.01, not 1'),
    (lambda p: {**p, 'position': np.array([[0, 0, 0], [0, np.nan, 0], [0, 0, 0]])},
     'point 1: position is not finite'),
    (lambda p: {**p, 'accel': np.zeros((3, 6)) + [0, 0, 0, 0, 0, np.inf]}, 'point 0: accel is not finite'),
    (lambda p: {**p, 'twist': np.zeros((2, 6))}, r'twist must have shape \(3, 6\), got \(2, 6\)'),
    (lambda p: {**p, 'times': [], 'position': np.zeros((0, 3))}, 'a trajectory needs at least one point'),
])
def test_points_that_cannot_be_interpolated_are_refused_with_the_reason(change, message):
    points = {'times': [0.0, 0.5, 1.0], 'position': np.zeros((3, 3)), 'quaternion': np.tile([0, 0, 0, 1.0], (3, 1)),
              'twist': np.zeros((3, 6)), 'accel': np.zeros((3, 6))}
    with pytest.raises(ValueError, match=message):
        Trajectory(**change(points))


# -- one sample at a time: sample_at in plain floats, sample_into in C (what the node's tick uses) ---------------

SAMPLE_FIELDS = ('position', 'quaternion', 'twist', 'accel')


SAMPLER = trajectory_sampler()


def assert_sample_at_equals_sample(trajectory, t, tolerance=1e-14):
    """sample_at(t_i) against sample(t): each quantity to `tolerance` of its scale on these samples (rounding: the
    two evaluate the same formulas in another order). sample_into, in Python and with the kernel's C sampler, gives
    sample_at's numbers exactly: the same formulas in the same order, sin and cos from the same C library."""
    batch = trajectory.sample(t)
    one = [trajectory.sample_at(float(ti)) for ti in t]
    for f, field in enumerate(SAMPLE_FIELDS):
        expected = getattr(batch, field)
        got = np.array([sample[f] for sample in one])
        assert all(type(x) is float for sample in one for x in sample[f])
        scale = max(np.abs(expected).max(), 1e-300)
        np.testing.assert_allclose(got, expected, rtol=0, atol=tolerance * scale, err_msg=field)
    for sampler in (None, SAMPLER) if SAMPLER is not None else (None,):
        into = [np.full((t.size, width), np.nan) for width in (3, 4, 6, 6)]
        for i, ti in enumerate(t):
            trajectory.sample_into(float(ti), *(array[i] for array in into), sampler)
        for f, field in enumerate(SAMPLE_FIELDS):
            np.testing.assert_array_equal(into[f], [sample[f] for sample in one], err_msg=f'{field}, {sampler}')


def times_all_over(trajectory, seed, count=80):
    """Random times across and around the points, the points themselves, just before them, far outside."""
    rng = np.random.default_rng(seed)
    t0, t1 = trajectory.start, trajectory.end
    return np.concatenate([rng.uniform(t0 - 0.3 * (t1 - t0), t1 + 0.3 * (t1 - t0), count), trajectory.times,
                           np.nextafter(trajectory.times, -np.inf), [t0 - 100.0, t1 + 100.0]])


@pytest.mark.parametrize('degree', DEGREES)
def test_sample_at_equals_sample_on_many_random_trajectories(degree):
    for seed in range(60):
        trajectory = build(degree, random_points(count=2 + seed % 6, seed=seed))
        assert_sample_at_equals_sample(trajectory, times_all_over(trajectory, seed))


@pytest.mark.parametrize('degree', DEGREES)
def test_sample_at_in_any_order_of_times(degree):
    """The segment it keeps from call to call never leaks into another time: forward, backward, jumping."""
    trajectory = build(degree, random_points(count=8, seed=3))
    t = times_all_over(trajectory, 3)
    for order in (np.sort(t), np.sort(t)[::-1], t):
        assert_sample_at_equals_sample(trajectory, order)


def test_sample_at_of_one_point_is_the_point_exactly():
    times, position, quaternion, twist, accel = (value[:1] for value in random_points())
    for trajectory in (Trajectory(times, position, quaternion, twist, accel), Trajectory(times, position, quaternion)):
        for t in (-3.0, float(times[0]), 50.0):
            got = trajectory.sample_at(t)
            batch = trajectory.sample(t)
            into = (np.empty(3), np.empty(4), np.empty(6), np.empty(6))
            trajectory.sample_into(t, *into, SAMPLER)
            for f, field in enumerate(SAMPLE_FIELDS):
                assert got[f] == tuple(getattr(batch, field)[0].tolist()) == tuple(into[f].tolist())


@pytest.mark.parametrize('angle', [0.0, 1e-9, 1e-4, 0.3, 0.4999, 0.5001, 2.0, np.pi - 1e-3, np.pi - 1e-7])
@pytest.mark.parametrize('degree', DEGREES)
def test_sample_at_equals_sample_for_rotations_near_zero_and_near_pi(angle, degree):
    """Consecutive points `angle` apart about a fixed axis, with rates: the rotation vector of a segment runs from 0
    to ~angle, across the switch between the series and the closed forms (0.5 rad) and up to pi."""
    axis = np.array([0.36, -0.48, 0.8])
    R0 = exp_so3(np.array([0.2, 0.1, -0.3]))
    R = np.array([R0, exp_so3(angle * axis) @ R0, exp_so3(2 * angle * axis) @ R0])
    rng = np.random.default_rng(7)
    points = (np.array([0.0, 0.4, 1.0]), rng.normal(0.0, 0.2, (3, 3)), matrix_to_quaternion(R),
              np.concatenate([rng.normal(0.0, 0.1, (3, 3)), np.outer([1.0, 0.5, -0.2], axis * angle)], -1),
              rng.normal(0.0, 0.5, (3, 6)))
    trajectory = build(degree, points)
    assert_sample_at_equals_sample(trajectory, times_all_over(trajectory, 1))


def test_sample_at_equals_sample_on_the_paper_trajectory_at_a_thousand_points_per_second():
    t = paper_example.sample_times(1000.0)
    exact = paper_example.motion(t)
    trajectory = Trajectory(t, exact.position, exact.quaternion, exact.twist, exact.accel)
    ticks = np.arange(-0.01, paper_example.DURATION + 0.01, 0.000997)       # about one tick per segment
    assert_sample_at_equals_sample(trajectory, ticks)


# -- construction in steps (what the node's intake does beside its ticks) -----------------------------------------

def long_points(count):
    """`count` points of the paper's motion at 1 kHz (velocities and accelerations)."""
    t = np.arange(count) * 1e-3
    m = paper_example.motion(t)
    return {'times': t, 'position': m.position, 'quaternion': m.quaternion, 'twist': m.twist, 'accel': m.accel}


def test_a_trajectory_built_in_steps_is_the_same_trajectory():
    points = long_points(3 * STEP + 5)
    pauses = []
    stepped = Trajectory(**points, pause=lambda: pauses.append(1))
    whole = Trajectory(**points)
    assert len(pauses) == 3 + 3       # between the slices of the checks, then of the segments
    # The same to rounding: numpy's vector loops may round the elements at a slice's end (its remainder loop)
    # otherwise than the same elements inside a longer array (seen on an AMD EPYC: 11 of 442 512 coefficients, by
    # 2e-16).
    for name in ('times', 'position', 'quaternion', 'twist', 'accel', '_coefficients'):
        whole_values = getattr(whole, name)
        np.testing.assert_allclose(getattr(stepped, name), whole_values, rtol=0,
                                   atol=1e-14 * np.abs(whole_values).max())


@pytest.mark.parametrize('point', [5, STEP - 1, STEP, 2 * STEP + 1])
def test_a_trajectory_built_in_steps_names_the_bad_point(point):
    points = long_points(2 * STEP + 10)
    points['twist'] = points['twist'].copy()
    points['twist'][point, 4] = np.inf
    with pytest.raises(ValueError, match=f'^point {point}: twist is not finite'):
        Trajectory(**points, pause=lambda: None)
    points = long_points(2 * STEP + 10)
    points['times'][point] = points['times'][point - 1]
    with pytest.raises(ValueError, match=f"^point {point}: time_from_start .* is not after point {point - 1}'s"):
        Trajectory(**points, pause=lambda: None)


def test_a_pause_that_raises_abandons_the_construction():
    class Superseded(Exception):
        pass

    def pause():
        raise Superseded
    with pytest.raises(Superseded):
        Trajectory(**long_points(STEP + 1), pause=pause)
