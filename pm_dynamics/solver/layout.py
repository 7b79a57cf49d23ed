"""The array layouts of the numpy pipeline, stated once.

Public face (Manipulator.solve, SolveResult, motion/): sample-first, (N, 3), (N, 4), (N, n), (N, n, 3).

Inside the solver: component-first, so that x, y and z are contiguous slabs and a dot or cross product is a handful
of whole-array operations (solver.vec3), with samples last so that broadcasting a platform vector or a limb constant
keeps numpy's inner loop long. For N samples, n limbs and K constraint normals:

    PlatformVector  (3, 1, N)      p, v, omega, a, epsilon: one vector per sample, broadcast over the limbs
    LimbVector      (3, n, N)      w_i, e_i, omega_i ...           LimbConstant  (3, n, 1)  a_i, masses ...
    LimbScalar      (n, N)         L_i, Ldot_i ...                 Rotations     (3, 3, N)  R[i, j, sample]
    NormalVector    (3, K, N)      constraint normals c           Wrench        (6, N)     [f; moment] at o'
    stacked matrices (N, rows, 6)  J_m, Z: one matrix per sample, for np.linalg

A `MotionBatch` holds N input samples as one (N, 25) array with named fields (one screen checks them all);
`MotionBatch.components` gives the pipeline its component-first views.
"""

from typing import NamedTuple

import numpy as np

PlatformVector = LimbVector = LimbScalar = LimbConstant = Rotations = NormalVector = Wrench = np.ndarray

# (name, width) in column order. The five 3-vectors p, v, omega, a, epsilon come first, in a row, so that one
# reshape gives them all component-first.
FIELDS = (('position', 3), ('twist', 6), ('accel', 6), ('quaternion', 4), ('wrench', 6))
WIDTH = sum(width for _, width in FIELDS)
_STARTS = np.cumsum([0] + [width for _, width in FIELDS])
COLUMNS = {name: slice(int(start), int(start) + width) for (name, width), start in zip(FIELDS, _STARTS)}   # of a row
INPUT_ORDER = ('position', 'quaternion', 'twist', 'accel', 'wrench')   # the order of solve's arguments
_WIDTHS = dict(FIELDS)
_FIELD_WIDTHS = tuple(width for _, width in FIELDS)
_NO_WRENCH = (0.0,) * _WIDTHS['wrench']
_TWIST, _QUATERNION, _WRENCH = COLUMNS['twist'], COLUMNS['quaternion'], COLUMNS['wrench']


class MotionComponents(NamedTuple):
    """One block of samples, component-first (views into one contiguous copy)."""

    position: PlatformVector
    velocity: PlatformVector
    omega: PlatformVector
    acceleration: PlatformVector
    epsilon: PlatformVector
    angular_rates: np.ndarray   # (3, 2, N): omega and epsilon side by side (rotated together)
    twist: Wrench               # (6, N) [v; omega]
    wrench: Wrench              # (6, N) external [F; T] at o'
    quaternion: np.ndarray      # (N, 4), unit, xyzw


class MotionBatch:
    """N platform motion samples (models.md conventions: base frame, twist [v, omega] and accel [a, epsilon] of the
    platform origin, quaternion xyzw, external wrench [F, T] at o') as one (N, 25) float array with named fields."""

    __slots__ = ('values',)
    # A sample every stage can compute (unit quaternion, zero motion): stands in for rejected samples.
    NEUTRAL = np.zeros(WIDTH)
    NEUTRAL[COLUMNS['quaternion'].stop - 1] = 1.0

    def __init__(self, values):
        self.values = values

    @classmethod
    def from_arrays(cls, position, quaternion, twist, accel, wrench=None):
        """Check the shapes of solve's arguments (one sample, or N with a leading axis; a (6,) wrench loads every
        sample; None: zero) and pack them; returns (batch, single). Raises ValueError naming the argument."""
        one = cls._one_sample(position, quaternion, twist, accel, wrench)
        if one is not None:
            return one, True
        single = np.ndim(position) == 1
        if wrench is None:
            wrench = np.zeros(np.shape(twist))
        elif not single and np.ndim(wrench) == 1:
            wrench = np.broadcast_to(wrench, (len(position), np.shape(wrench)[0]))
        arrays = [np.asarray(value, dtype=float) for value in (position, twist, accel, quaternion, wrench)]  # FIELDS
        samples = () if single else arrays[0].shape[:1]
        if [array.shape for array in arrays] != [samples + (width,) for _, width in FIELDS]:
            _raise_shape_error(dict(zip([name for name, _ in FIELDS], arrays)), single)
        # C order whatever the inputs' (columns picked out of a table may be Fortran-ordered): the kernel
        # reads the rows.
        return cls(np.ascontiguousarray(np.concatenate(arrays, axis=-1).reshape(-1, WIDTH))), single

    @classmethod
    def _one_sample(cls, position, quaternion, twist, accel, wrench):
        """The batch of one sample given as flat sequences of numbers (a control tick's tuples), made by one numpy
        call; None for anything else (arrays included: numpy joins those faster), which the general path of
        from_arrays checks and words."""
        if isinstance(position, np.ndarray):
            return None
        parts = (position, twist, accel, quaternion, _NO_WRENCH if wrench is None else wrench)   # FIELDS' order
        try:
            if tuple(map(len, parts)) != _FIELD_WIDTHS:
                return None
            values = np.array([value for part in parts for value in part], dtype=float)
        except (TypeError, ValueError):
            return None
        return cls(values.reshape(1, WIDTH)) if values.shape == (WIDTH,) else None

    def __len__(self):
        return len(self.values)

    def __getitem__(self, rows):
        return MotionBatch(self.values[rows])

    def field(self, name):
        """(N, width) view of one field."""
        return self.values[:, COLUMNS[name]]

    position = property(lambda self: self.values[:, COLUMNS['position']], doc='(N, 3) m')
    quaternion = property(lambda self: self.values[:, _QUATERNION], doc='(N, 4) xyzw')
    twist = property(lambda self: self.values[:, _TWIST], doc='(N, 6) [v, omega]')
    accel = property(lambda self: self.values[:, COLUMNS['accel']], doc='(N, 6) [a, epsilon]')
    wrench = property(lambda self: self.values[:, _WRENCH], doc='(N, 6) [F, T] at o\'')

    def normalized(self):
        """This batch with its quaternions divided by their norms (in place); returns it."""
        quaternion = self.quaternion
        quaternion /= np.sqrt(np.add.reduce(quaternion * quaternion, 1))[:, None]
        return self

    def replace_rejected(self, good):
        """A copy with the samples where ``good`` (N,) is False replaced by NEUTRAL."""
        return MotionBatch(np.where(good[:, None], self.values, self.NEUTRAL))

    def without(self, *names):
        """A copy with the named fields set to zero (the force breakdown switches causes off this way)."""
        values = self.values.copy()
        for name in names:
            values[:, COLUMNS[name]] = 0.0
        return MotionBatch(values)

    def components(self):
        """The block's component-first views (MotionComponents): one contiguous copy, on which ufuncs take fast
        paths."""
        columns = np.ascontiguousarray(self.values.T)
        p, v, omega, a, epsilon = columns[:15].reshape(5, 3, 1, -1)
        # omega and epsilon are the 3rd and 5th of the five vectors: every other one from the 3rd, as one view.
        angular_rates = columns[:15].reshape(5, 3, -1)[2::2].transpose(1, 0, 2)
        return MotionComponents(p, v, omega, a, epsilon, angular_rates, columns[_TWIST], columns[_WRENCH],
                                columns[_QUATERNION].T)


def _raise_shape_error(arrays, single):
    """The first input of a wrong shape, or a different number of samples, as a ValueError."""
    for name in INPUT_ORDER:
        array, size = arrays[name], _WIDTHS[name]
        if array.shape[-1:] != (size,) or array.ndim != 2 - single:
            expected = f'({size},)' if single else f'(N, {size})'
            raise ValueError(f'{name} must have shape {expected}, got {array.shape}')
    raise ValueError(f'position, quaternion, twist, accel and wrench need the same number of samples, '
                     f'got {[len(arrays[name]) for name in INPUT_ORDER]}')
