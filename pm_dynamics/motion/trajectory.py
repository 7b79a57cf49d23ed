"""Platform trajectories through way-points, sampled at any time (what the node does every tick).

A trajectory is a list of points (t_k, pose (p_k, R_k), optional twist V_k, optional acceleration A_k),
models.md conventions: twist [v, omega] and acceleration [a, epsilon] of the platform origin, base frame.
Between consecutive points each of the six coordinates y = [p, phi] follows a Hermite polynomial in time:

- quintic when the points carry twists and accelerations (position, rate and second rate match at both ends),
- cubic with twists only,
- linear with poses only (constant velocity, zero acceleration within a segment).

The orientation of segment k is R(t) = exp([phi(t)]x) R_k: phi is the rotation vector of the increment
relative to the segment's start, in the base frame, from phi(t_k) = 0 to phi(t_k+1) = log(R_k+1 R_k^T) (the
shortest rotation: consecutive points must be less than pi apart). With J the left Jacobian of SO(3),

    omega = J(phi) phi',        epsilon = J(phi) phi'' + J'(phi, phi') phi',

so the end conditions on phi' and phi'' follow from the points' omega and epsilon, and the sampled omega and
epsilon are the exact derivatives of the sampled orientation (never a component-wise quaternion blend).

Outside the points: before the first point's time the trajectory holds the first pose at rest (zero twist and
acceleration); after the last point's time it holds the last pose at rest. A one-point trajectory is a set-point:
every sample is that point, with its own twist and acceleration (zero where it has none).

`sample` takes any number of times (numpy); `sample_at` one time in plain floats (trajectory_scalar.py), and
`sample_into` the same into arrays, its segments evaluated in C when given the kernel's sampler: what a control
tick uses (kernels.sample_path). A long trajectory can be built a slice of STEP points at a time (`pause`), beside
real-time work.
"""

import numpy as np

from ..tolerances import QUATERNION_NORM_TOLERANCE
from .motion import Motion
from .so3 import angular_rates, log_so3, quaternion_product, quaternion_to_matrix, rotation_quaternion, \
    rotation_vector_rate
from .trajectory_scalar import SampleCursor

SEGMENT_WIDTH = 42      # numbers per segment in Trajectory's table (6 x 6 coefficients, q0, t0, T)
STEP = 4096     # points per slice of a construction in steps (Trajectory's `pause`)


def hermite_coefficients(y0, y1, v0=None, v1=None, a0=None, a1=None, duration=1.0):
    """Coefficients c_j (..., degree + 1, m) of y(s) = sum_j c_j s^j, s = (t - t0) / duration in [0, 1], that
    match the values y, rates v (and second rates a) at both ends: linear, cubic or quintic Hermite."""
    T = np.asarray(duration, dtype=float)[..., None]
    dy = y1 - y0
    if v0 is None:
        return np.stack([y0, dy], axis=-2)
    V0, V1 = v0 * T, v1 * T
    if a0 is None:
        return np.stack([y0, V0, 3.0 * dy - 2.0 * V0 - V1, -2.0 * dy + V0 + V1], axis=-2)
    A0, A1 = a0 * T ** 2, a1 * T ** 2
    return np.stack([y0, V0, 0.5 * A0,
                     10.0 * dy - 6.0 * V0 - 4.0 * V1 - 1.5 * A0 + 0.5 * A1,
                     -15.0 * dy + 8.0 * V0 + 7.0 * V1 + 1.5 * A0 - A1,
                     6.0 * dy - 3.0 * (V0 + V1) - 0.5 * (A0 - A1)], axis=-2)


def polynomial_derivatives(coefficients, s, duration):
    """y, dy/dt, d2y/dt2 (..., m) of y(s) = sum_j c_j s^j at s = (t - t0) / duration."""
    degree = coefficients.shape[-2] - 1
    j = np.arange(degree + 1)
    # s^j by repeated products (not numpy's pow): plain float arithmetic, which trajectory_scalar repeats exactly.
    s_powers = np.cumprod(np.concatenate([np.ones(np.shape(s) + (1,)), np.repeat(s[..., None], degree, -1)], -1), -1)
    powers = s_powers[..., np.maximum(j - np.array([[0], [1], [2]]), 0)]          # (..., 3, degree + 1)
    factors = np.array([np.ones(degree + 1), j, j * (j - 1)])
    T = np.asarray(duration, dtype=float)[..., None, None]
    weights = factors * powers / np.concatenate([np.ones_like(T), T, T * T], -2)
    return tuple(np.einsum('...j,...jm->...m', weights[..., d, :], coefficients) for d in range(3))


def _checked_points(times, arrays, first, last):
    """Check the points first .. last - 1 (their time after the point before); returns their quaternions
    normalized. Raises ValueError naming the first point that cannot be interpolated."""
    for name, value in arrays.items():
        if value is None:
            continue
        bad = np.flatnonzero(~np.all(np.isfinite(value[first:last]), axis=-1))
        if bad.size:
            k = first + bad[0]
            raise ValueError(f'point {k}: {name} is not finite: {value[k].tolist()}')
    if not np.all(np.isfinite(times[first:last])):
        raise ValueError(f'point {first + np.flatnonzero(~np.isfinite(times[first:last]))[0]}: time is not finite')
    steps = np.flatnonzero(np.diff(times[max(first - 1, 0):last]) <= 0.0)
    if steps.size:
        k = max(first - 1, 0) + steps[0] + 1
        raise ValueError(f'point {k}: time_from_start {times[k]:.9g} s is not after point {k - 1}\'s '
                         f'{times[k - 1]:.9g} s (times must increase strictly)')
    quaternion = arrays['quaternion'][first:last]
    norms = np.linalg.norm(quaternion, axis=-1)
    off = np.flatnonzero(np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE)
    if off.size:   # as Manipulator.solve: a small error is normalized away, a large one is a mistake
        k = off[0]
        raise ValueError(f'point {first + k}: quaternion {quaternion[k].tolist()} has norm {norms[k]:.6g}, '
                         'not 1 (x, y, z, w order)')
    return quaternion / norms[:, None]


class Trajectory:
    """Way-points of the platform, sampled with `sample` (see the module docstring for the interpolation).

    times (K,) strictly increasing (s); position (K, 3); quaternion (K, 4) xyzw, unit within
    QUATERNION_NORM_TOLERANCE (normalized here); twist (K, 6) or None; accel (K, 6) or None (only with twists).
    Raises ValueError naming the point when the points cannot be interpolated. `pause`, if given, is called
    between slices of STEP points of the construction (it may raise to abandon it).
    """

    def __init__(self, times, position, quaternion, twist=None, accel=None, pause=None):
        times = np.asarray(times, dtype=float).reshape(-1)
        count = times.size
        if count == 0:
            raise ValueError('a trajectory needs at least one point')
        arrays = {'position': (position, 3), 'quaternion': (quaternion, 4), 'twist': (twist, 6),
                  'accel': (accel, 6)}
        if accel is not None and twist is None:
            raise ValueError('accelerations need velocities too: give both, velocities only, or neither')
        checked = {}
        for name, (value, width) in arrays.items():
            if value is not None:
                value = np.asarray(value, dtype=float)
                if value.shape != (count, width):
                    raise ValueError(f'{name} must have shape ({count}, {width}), got {value.shape}')
            checked[name] = value
        # With `pause`, a slice of STEP points at a time: a thread building a long trajectory beside real-time work
        # gives that work the interpreter between slices (numpy keeps it through many calls on a whole array).
        step = count if pause is None else STEP
        quaternion = np.empty((count, 4))
        for first in range(0, count, step):
            if first:
                pause()
            quaternion[first:first + step] = _checked_points(times, checked, first, first + step)

        self.times = times
        self.position = checked['position']
        self.quaternion = quaternion
        self.twist = checked['twist']
        self.accel = checked['accel']
        self.degree = 5 if self.accel is not None else 3 if self.twist is not None else 1
        if count > 1:
            # One row per segment (SEGMENT_WIDTH): the coefficients c_0 .. c_5 of each coordinate (zero beyond the
            # degree), coordinate by coordinate, then q0 (xyzw), t0 and the duration T (s): what the kernel's
            # sampler reads (Trajectory.sample_into); `_coefficients` (K - 1, degree + 1, 6) is a view of it.
            table = np.zeros((count - 1, 7, 6))     # rows 0-5: coordinates' c_0 .. c_5; row 6: q0, t0, T
            for first in range(0, count - 1, step):
                if first:
                    pause()
                last = min(first + step, count - 1)
                table[first:last, :6, :self.degree + 1] = np.swapaxes(self._segment_coefficients(first, last), -1, -2)
                table[first:last, 6, :4] = quaternion[first:last]
                table[first:last, 6, 4], table[first:last, 6, 5] = times[first:last], np.diff(times[first:last + 1])
            self._segments = table.reshape(count - 1, SEGMENT_WIDTH)            # views, never copies
            self._coefficients = np.swapaxes(table[:, :6, :self.degree + 1], -1, -2)
        self._cursor = SampleCursor(self)

    @property
    def start(self):
        return self.times[0]

    @property
    def end(self):
        return self.times[-1]

    def _segment_coefficients(self, first, last):
        """Hermite coefficients of y = [p, phi] on the segments first .. last - 1 (last - first, degree + 1, 6)."""
        points = slice(first, last + 1)
        R = quaternion_to_matrix(self.quaternion[points])
        R0, R1 = R[:-1], R[1:]
        phi1 = log_so3(R1 @ np.swapaxes(R0, -1, -2))
        position = self.position[points]
        y0 = np.concatenate([position[:-1], np.zeros_like(phi1)], -1)
        y1 = np.concatenate([position[1:], phi1], -1)
        duration = np.diff(self.times[points])
        if self.twist is None:
            return hermite_coefficients(y0, y1, duration=duration)
        twist = self.twist[points]
        v0, v1 = twist[:-1], twist[1:].copy()
        dphi1 = rotation_vector_rate(phi1, v1[:, 3:])
        v1[:, 3:] = dphi1
        if self.accel is None:
            return hermite_coefficients(y0, y1, v0, v1, duration=duration)
        accel = self.accel[points]
        a0, a1 = accel[:-1], accel[1:].copy()
        # phi'' = J^-1 (epsilon - J' phi'), from `angular_rates`; at phi = 0, phi'' = epsilon.
        bias = angular_rates(phi1, dphi1, np.zeros_like(dphi1))[1]
        a1[:, 3:] = rotation_vector_rate(phi1, a1[:, 3:] - bias)
        return hermite_coefficients(y0, y1, v0, v1, a0, a1, duration=duration)

    def sample(self, t):
        """Pose, twist and acceleration at times t (scalar or (N,), s, on the points' time axis): a Motion
        with arrays of shape (N, ...) (N = 1 for a scalar t)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self.times.size == 1:
            return Motion(t=t, position=np.repeat(self.position, t.size, 0),
                          quaternion=np.repeat(self.quaternion, t.size, 0),
                          twist=np.repeat(self.twist if self.twist is not None else np.zeros((1, 6)), t.size, 0),
                          accel=np.repeat(self.accel if self.accel is not None else np.zeros((1, 6)), t.size, 0))
        # Segment k covers [t_k, t_k+1), the last one also t = t_K; outside the points: hold at rest.
        k = np.clip(np.searchsorted(self.times, t, side='right') - 1, 0, self.times.size - 2)
        duration = self.times[k + 1] - self.times[k]
        s = np.clip((t - self.times[k]) / duration, 0.0, 1.0)
        y, dy, ddy = polynomial_derivatives(self._coefficients[k], s, duration)
        moving = ((t >= self.start) & (t <= self.end))[:, None]
        omega, epsilon = angular_rates(y[:, 3:], dy[:, 3:], ddy[:, 3:])
        return Motion(t=t, position=y[:, :3], quaternion=quaternion_product(rotation_quaternion(y[:, 3:]),
                                                                              self.quaternion[k]),
                      twist=np.where(moving, np.concatenate([dy[:, :3], omega], -1), 0.0),
                      accel=np.where(moving, np.concatenate([ddy[:, :3], epsilon], -1), 0.0))

    def sample_at(self, t):
        """The sample at one time t (s, a float): (position (3,), quaternion (4,) xyzw, twist (6,), accel (6,)),
        tuples of floats equal to `sample(t)`'s to rounding, computed without numpy (pm_dynamics.trajectory_scalar)
        in a few microseconds. Calls from one thread at a time."""
        return self._cursor.sample_at(t)

    def sample_into(self, t, position, quaternion, twist, accel, sampler=None):
        """`sample_at(t)` written into float arrays position (3,), quaternion (4,), twist (6,), accel (6,); with
        ``sampler`` (a kernels TrajectorySampler) the segment's polynomials are evaluated in C, the same formulas in
        the same order (src/trajectory_sample.c). Calls from one thread at a time."""
        cursor = self._cursor
        # In the segment of the last call (most ticks) t is on it; else the cursor finds it, or the pose at rest.
        fixed = None if cursor.t0 <= t < cursor.t1 else cursor.fixed_sample(t)
        if fixed is None and sampler is not None:
            sampler.sample(cursor.values, t, position, quaternion, twist, accel)
        else:
            position[:], quaternion[:], twist[:], accel[:] = cursor.sample_at(t) if fixed is None else fixed
