"""One sample of a Trajectory in plain Python floats: `Trajectory.sample_at`, and the segment bookkeeping of
`Trajectory.sample_into`, whose C sampler (kernels: src/trajectory_sample.c, what a control tick uses) repeats these
formulas in the same order.

The formulas of trajectory.py's vectorized `sample` (see there and so3.py): on segment k the six coordinates y = [p, phi]
follow their Hermite polynomial in s = (t - t_k) / T_k; R = exp([phi]x) R_k, omega = J(phi) phi',
epsilon = J(phi) phi'' + J'(phi, phi') phi'; before the first point the first pose at rest, after the last point
the last one at rest. Here they are evaluated for one time with Python floats and tuples: no numpy call, so a
sample costs ~10 us where `sample` of one time spends ~100 us in numpy's per-call overhead. The polynomials are
summed in the order `sample` sums them (bitwise the same positions); the rest agrees to rounding (~1e-16 relative:
numpy's sin, cos and small matrix products round differently). The C sampler gives these numbers exactly.
"""

import math

from .so3 import _SERIES, _SMALL_ANGLE

# so3's Taylor series of a, b, a'/theta, b'/theta in x = theta^2 (below _SMALL_ANGLE), highest power first.
_SERIES_HORNER = tuple(tuple(row[::-1]) for row in _SERIES.tolist())
_ZERO = (0.0,) * 6


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def angular_rates_of_one(phi, dphi, ddphi):
    """omega = J(phi) phi' and epsilon = J(phi) phi'' + J'(phi, phi') phi' (3-tuples) for one sample, as
    so3.angular_rates: J = I + a [phi]x + b [phi]x^2, a = (1 - cos theta) / theta^2,
    b = (theta - sin theta) / theta^3, J' phi' = a' phi x phi' + b' phi x (phi x phi') + b phi' x (phi x phi')."""
    theta = math.sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2])
    if theta < _SMALL_ANGLE:
        x = theta * theta
        a, b, da, db = (((((r0 * x + r1) * x + r2) * x + r3) * x + r4) * x + r5
                        for r0, r1, r2, r3, r4, r5 in _SERIES_HORNER)
    else:
        s, c = math.sin(theta), math.cos(theta)
        t2, t3 = theta * theta, theta * theta * theta
        a, b = (1.0 - c) / t2, (theta - s) / t3
        da, db = s / t3 - 2.0 * (1.0 - c) / (t2 * t2), (1.0 - c) / (t2 * t2) - 3.0 * (theta - s) / (t2 * t3)
    rate = phi[0] * dphi[0] + phi[1] * dphi[1] + phi[2] * dphi[2]
    c1 = _cross(phi, dphi)
    d1 = _cross(phi, ddphi)
    (x1, y1, z1), (x2, y2, z2) = c1, _cross(phi, c1)
    (e1, f1, g1), (e2, f2, g2), (e3, f3, g3) = d1, _cross(phi, d1), _cross(dphi, c1)
    da, db = da * rate, db * rate
    omega = (dphi[0] + a * x1 + b * x2, dphi[1] + a * y1 + b * y2, dphi[2] + a * z1 + b * z2)
    epsilon = (ddphi[0] + a * e1 + b * e2 + da * x1 + db * x2 + b * e3,
               ddphi[1] + a * f1 + b * f2 + da * y1 + db * y2 + b * f3,
               ddphi[2] + a * g1 + b * g2 + da * z1 + db * z2 + b * g3)
    return omega, epsilon


def orientation_of_one(phi, q0):
    """exp([phi]x) R(q0) as a quaternion xyzw (4-tuple), as so3.quaternion_product(so3.rotation_quaternion(phi),
    q0): the increment [sin(theta/2) phi/theta, cos(theta/2)] times q0 (Hamilton product)."""
    theta = math.sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2])
    x = math.pi * (theta / (2.0 * math.pi))     # sin(theta/2)/theta = sinc(theta / 2 pi) / 2, as numpy's sinc
    scale = 0.5 * (math.sin(x) / x if x else 1.0)
    pv, pw = (scale * phi[0], scale * phi[1], scale * phi[2]), math.cos(0.5 * theta)
    qv, qw = q0[:3], q0[3]
    c = _cross(pv, qv)
    return (pw * qv[0] + qw * pv[0] + c[0], pw * qv[1] + qw * pv[1] + c[1], pw * qv[2] + qw * pv[2] + c[2],
            pw * qw - (pv[0] * qv[0] + pv[1] * qv[1] + pv[2] * qv[2]))


class SampleCursor:
    """Trajectory.sample_at's state: the segment of the last call, its polynomials as tuples of floats (loaded when
    the time leaves it: for ticks moving forward, rarely, and mostly into the next one). One thread at a time."""

    def __init__(self, trajectory):
        self.trajectory = trajectory
        self.times = trajectory.times
        self.segment, self.t0, self.t1, self.columns, self.values = -1, math.inf, -math.inf, None, None
        if self.times.size == 1:
            self.fixed = (tuple(trajectory.position[0].tolist()), tuple(trajectory.quaternion[0].tolist()),
                          tuple(trajectory.twist[0].tolist()) if trajectory.twist is not None else _ZERO,
                          tuple(trajectory.accel[0].tolist()) if trajectory.accel is not None else _ZERO)
            return
        self.fixed = None
        self.start, self.end = float(self.times[0]), float(self.times[-1])
        # Before the first point: its pose exactly (sample's polynomial at s = 0 is y_0 and exp(0) = I).
        self.before = (tuple(trajectory.position[0].tolist()), tuple(trajectory.quaternion[0].tolist()), _ZERO, _ZERO)
        self.after = None      # the last segment's pose at s = 1, on first use

    def sample_at(self, t):
        fixed = self.fixed_sample(t)
        return self._moving(t) if fixed is None else fixed

    def fixed_sample(self, t):
        """The sample at t if it is a pose at rest (before the first point, after the last) or the one point's, as
        sample_at gives it; else None, with t's segment loaded: `values`, its row of the trajectory's segment table
        (42,: the six coordinates' coefficients c_0 .. c_5, coordinate by coordinate, q0 xyzw, t0, T), what kernels'
        TrajectorySampler evaluates."""
        if self.fixed is not None:
            return self.fixed
        if not t >= self.start:
            return self.before
        if t > self.end:
            if self.after is None:
                position, quaternion, _, _ = self._moving(self.end)
                self.after = (position, quaternion, _ZERO, _ZERO)
            return self.after
        if not self.t0 <= t < self.t1:
            self._find(t)
        return None

    def _moving(self, t):
        if not self.t0 <= t < self.t1:
            self._find(t)
        if self.columns is None:         # the segment's polynomials as floats, for this Python evaluation only
            row = self.trajectory._segments[self.segment]
            self.columns, self.q0 = row[:36].reshape(6, 6).tolist(), tuple(row[36:40].tolist())
        T, T2 = self.duration, self.duration2
        s = min((t - self.t0) / T, 1.0)
        # As trajectory.polynomial_derivatives: d^r y/dt^r = sum_j c_j (j!/(j - r)! s^(j - r) / T^r), the powers
        # by repeated products, the weights rounded as there, the sums in the order of j.
        s2 = s * s
        s3 = s2 * s
        s4 = s3 * s
        w1, w2, w3, w4, w5 = 1.0 / T, 2 * s / T, 3 * s2 / T, 4 * s3 / T, 5 * s4 / T
        v2, v3, v4, v5 = 2.0 / T2, 6 * s / T2, 12 * s2 / T2, 20 * s3 / T2
        s5 = s4 * s
        columns = self.columns
        y = [c0 + s * c1 + s2 * c2 + s3 * c3 + s4 * c4 + s5 * c5 for c0, c1, c2, c3, c4, c5 in columns]
        dy = [w1 * c1 + w2 * c2 + w3 * c3 + w4 * c4 + w5 * c5 for _, c1, c2, c3, c4, c5 in columns]
        ddy = [v2 * c2 + v3 * c3 + v4 * c4 + v5 * c5 for _, _, c2, c3, c4, c5 in columns]
        omega, epsilon = angular_rates_of_one(y[3:], dy[3:], ddy[3:])
        return ((y[0], y[1], y[2]), orientation_of_one(y[3:], self.q0),
                (dy[0], dy[1], dy[2]) + omega, (ddy[0], ddy[1], ddy[2]) + epsilon)

    def _find(self, t):
        """Load the segment of t in [start, end]: [t_k, t_k+1), the last one also t = t_K (as `sample`)."""
        times, last = self.times, self.times.size - 2
        k = self.segment + 1
        if not (0 <= k <= last and times[k] <= t < times[k + 1]):
            k = min(int(times.searchsorted(t, side='right')) - 1, last)
        if k == self.segment:
            return
        self.t0, self.t1 = float(times[k]), float(times[k + 1])
        self.duration = self.t1 - self.t0
        self.duration2 = self.duration * self.duration
        self.segment, self.columns, self.values = k, None, self.trajectory._segments[k]
