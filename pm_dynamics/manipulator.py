"""Manipulator: a mechanism and its inverse dynamics, solved for one sample or a batch of samples."""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import constraints
from .constraints import JointSet
from .dynamics import InertialParameters, actuator_forces, actuator_jacobian, limb_wrench, platform_wrench
from .errors import ConfigError, MotionError, SampleProblem
from .kinematics import LimbGeometry, limb_acceleration, limb_pose, limb_velocity
from .mechanism import DEFAULT_NODE_NAME, MODELS, Mechanism, load_parameter_file
from .rotation import quaternion_to_matrix

# Tolerances of the sample checks (all dimensionless).
QUATERNION_NORM_TOLERANCE = 1e-3   # |q| may be off 1 by this much (then it is normalized), no more
POSE_TOLERANCE = 1e-6              # |cos| of an R axis to its limb; 1 - cos of a welded limb to its axis
GIMBAL_LOCK_TOLERANCE = 1e-6       # sin^2 of the angle between a U joint's axis and its limb
REGULARITY_TOLERANCE = 1e-9        # normalized determinant of the actuation (see dynamics.actuator_forces)
DEFAULT_MOTION_TOLERANCE = 1e-6    # constraint residual relative to the motion's scale
BLOCK = 4096                       # samples per block: the working set of a block stays in cache


@dataclass(frozen=True)
class ForceBreakdown:
    """Eq. 39, F = D Vdot + H V + G + E: the inertial, velocity (Coriolis/centrifugal), gravity and
    external-load parts of the actuator forces; shaped like the forces and summing to them."""

    inertial: np.ndarray
    velocity: np.ndarray
    gravity: np.ndarray
    external: np.ndarray


class SolveResult:
    """Per-sample results, (n,) or (N, n) arrays in the order of the limbs' names (limb vectors: (..., n, 3)).

    ``breakdown`` and ``condition`` are computed on first access, so ``solve`` pays for neither.
    """

    def __init__(self, manipulator, inputs, model, single, outputs):
        self._manipulator, self._inputs, self._single = manipulator, inputs, single
        self.model = model
        self.names = manipulator.names
        out = {key: value[0] if single else value for key, value in outputs.items()}
        self.lengths = out['lengths']
        self.velocities = out['velocities']
        self.accelerations = out['accelerations']
        self.forces = out['forces']
        self.limb_omega = out['limb_omega']
        self.limb_epsilon = out['limb_epsilon']

    @cached_property
    def breakdown(self):
        parts = self._manipulator._force_breakdown(self._inputs, self.model)
        return ForceBreakdown(*(part[0] if self._single else part for part in parts))

    @cached_property
    def condition(self):
        """Condition number (2-norm) of J_D = J_m J_B, J_B an orthonormal basis of the allowed twists."""
        condition = self._manipulator._condition(self._inputs)
        return condition[0] if self._single else condition


class Manipulator:
    """A parallel manipulator's inverse dynamics (models.md conventions: SI, base frame, xyzw quaternions)."""

    def __init__(self, mechanism, motion_tolerance=DEFAULT_MOTION_TOLERANCE):
        self.mechanism = mechanism
        self.motion_tolerance = float(motion_tolerance)
        self.geometry = LimbGeometry.from_mechanism(mechanism)
        self.joints = JointSet.from_mechanism(mechanism)
        self.inertial = InertialParameters.from_mechanism(mechanism)
        # Allowed range of k = u . w per joint: U away from gimbal lock, R perpendicular, welded along its axis.
        kind = self.joints.joint_kind
        self._joint_kind = {name: kind == name for name in 'URW'}
        locked, tilted = np.sqrt(1.0 - GIMBAL_LOCK_TOLERANCE), POSE_TOLERANCE
        self._joint_k_low = np.select([kind == 'U', kind == 'R'], [-locked, -tilted], 1.0 - POSE_TOLERANCE)
        self._joint_k_high = np.select([kind == 'U', kind == 'R'], [locked, tilted], np.inf)
        strokes = [limb.stroke or (-np.inf, np.inf) for limb in mechanism.limbs]
        self._stroke_min, self._stroke_max = np.array(strokes).T
        # Lengths outside [_length_low, _length_high] (n, 1) are out of stroke or zero.
        self._length_low = np.maximum(self._stroke_min - 1e-9, 1e-9)[:, None]
        self._length_high = self._stroke_max[:, None] + 1e-9

    @classmethod
    def from_parameters(cls, params):
        """From a flat ``{dotted name: value}`` dict; ``motion_tolerance`` is optional (relative, default 1e-6)."""
        tolerance = params.get('motion_tolerance', DEFAULT_MOTION_TOLERANCE)
        if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not 0.0 < tolerance < 1.0:
            raise ConfigError('motion_tolerance', f'must be a number in (0, 1), got {tolerance!r}')
        return cls(Mechanism.from_parameters(params), tolerance)

    @classmethod
    def from_yaml(cls, path, node_name=DEFAULT_NODE_NAME):
        """From a ROS 2 parameter file (the section of ``node_name``, or ``/**``)."""
        return cls.from_parameters(load_parameter_file(path, node_name))

    @property
    def names(self):
        return self.mechanism.names

    @property
    def dof(self):
        return len(self.mechanism.limbs)

    def solve(self, position, quaternion, twist, accel, wrench=None, model=None):
        """Actuator forces and limb motion for platform motion samples (models.md conventions).

        position (3,), quaternion (4,) xyzw, twist (6,) = [v, omega], accel (6,) = [a, epsilon] and the
        external wrench (6,) = [F, T] at o' (default zero), all in the base frame; or N samples of each with
        a leading axis N (a (6,) wrench then loads every sample). ``model``: 'improved' or 'classical'
        (default: the configured one).
        Raises MotionError listing every sample that cannot be solved, and why.
        """
        model = self.mechanism.model if model is None else model
        if model not in MODELS:
            raise ValueError(f'model must be one of {list(MODELS)}, got {model!r}')
        inputs, single, problems = self._prepare(position, quaternion, twist, accel, wrench)
        count = len(inputs[0])
        if problems:   # keep the rejected samples' stand-ins out of every computation
            good = np.ones(count, bool)
            good[[p.sample for p in problems]] = False
            computed = tuple(np.where(good[:, None], part, self._safe_sample(part)) for part in inputs)
        else:
            good, computed = None, inputs
        with np.errstate(all='ignore'):   # bad samples give inf/nan; each one is reported, none is returned
            blocks = []
            for rows in _blocks(count):
                result, block_problems = self._evaluate(*(part[rows] for part in computed),
                                                        self.mechanism.gravity, model, check=True)
                problems += [p for p in _offset(block_problems, rows.start) if good is None or good[p.sample]]
                blocks.append(result)
        if problems:
            raise MotionError(problems, count)
        outputs = blocks[0] if len(blocks) == 1 else {key: np.concatenate([b[key] for b in blocks])
                                                      for key in blocks[0]}
        return SolveResult(self, inputs, model, single, outputs)

    # -- internals -------------------------------------------------------------------------------

    def _safe_sample(self, part):
        """A stand-in for samples whose input is already rejected (keeps the block free of NaN)."""
        identity = {3: np.zeros(3), 4: np.array([0.0, 0.0, 0.0, 1.0]), 6: np.zeros(6)}
        return identity[part.shape[-1]]

    _INPUTS = (('position', 3), ('quaternion', 4), ('twist', 6), ('accel', 6), ('wrench', 6))
    _COLUMNS = ((0, 3), (3, 7), (7, 13), (13, 19), (19, 25))

    def _prepare(self, position, quaternion, twist, accel, wrench):
        """Inputs as (N, k) float arrays, the quaternions normalized; problems of non-finite or non-unit input."""
        single = np.ndim(position) == 1
        if wrench is None:
            wrench = np.zeros(np.shape(twist))
        elif not single and np.ndim(wrench) == 1:   # one constant load for every sample
            wrench = np.broadcast_to(wrench, (len(position), np.shape(wrench)[0]))
        arrays = []
        for (name, size), value in zip(self._INPUTS, (position, quaternion, twist, accel, wrench)):
            array = np.asarray(value, dtype=float)
            if array.shape[-1:] != (size,) or array.ndim != 2 - single:
                expected = f'({size},)' if single else f'(N, {size})'
                raise ValueError(f'{name} must have shape {expected}, got {array.shape}')
            arrays.append(array)
        if not single and len({len(a) for a in arrays}) > 1:
            raise ValueError(f'position, quaternion, twist, accel and wrench need the same number of samples, '
                             f'got {[len(a) for a in arrays]}')
        # One (N, 25) array: a single finiteness test, and the five inputs are views of it.
        stacked = np.concatenate(arrays, axis=-1).reshape(-1, 25)
        position, quaternion, twist, accel, wrench = (stacked[:, a:b] for a, b in self._COLUMNS)
        norms = np.sqrt(np.add.reduce(quaternion * quaternion, 1))
        problems = []
        if not (_all(np.isfinite(stacked)) and _all(np.abs(norms - 1.0) <= QUATERNION_NORM_TOLERANCE)):
            for (name, _), array in zip(self._INPUTS, (position, quaternion, twist, accel, wrench)):
                for sample in np.flatnonzero(~np.isfinite(array).all(axis=1)):
                    problems.append(SampleProblem(int(sample), f'{name} is not finite: {array[sample].tolist()}'))
            for sample in np.flatnonzero(np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE):
                if np.isfinite(norms[sample]):
                    problems.append(SampleProblem(int(sample), f'quaternion {quaternion[sample].tolist()} has norm '
                                                               f'{norms[sample]:.6g}, not 1 (x, y, z, w order)'))
        with np.errstate(all='ignore'):
            quaternion /= norms[:, None]
        return (position, quaternion, twist, accel, wrench), single, problems

    def _evaluate(self, p, q, V, Vd, W_ext, gravity, model, check):
        """The whole pipeline on one block of samples; returns (outputs, problems)."""
        R = quaternion_to_matrix(q).transpose(1, 2, 0)                  # (3, 3, N)
        v, omega, a, epsilon = (x.T[:, None, :] for x in (V[:, :3], V[:, 3:], Vd[:, :3], Vd[:, 3:]))
        pose = limb_pose(self.geometry, p.T[:, None, :], R)
        vel = limb_velocity(self.geometry, pose, v, omega)
        acc = limb_acceleration(self.geometry, pose, vel, omega, a, epsilon)
        J_m = actuator_jacobian(pose)
        normals = Z = None
        if self.joints.has_constraints:
            normals = constraints.constraint_normals(self.joints, R, pose, vel, omega)
            Z = constraints.constraint_wrenches(self.joints, self.geometry, pose, normals)
        g = gravity[:, None]
        W = (platform_wrench(self.inertial, R, pose.points[:, -1], omega[:, 0], acc.a_com, epsilon[:, 0], g)
             + limb_wrench(self.inertial, pose, vel, acc, g[:, :, None], self.geometry.spin_on_platform, model)
             - W_ext.T)
        solved = actuator_forces(J_m, Z, W)
        improved = model == 'improved'
        outputs = {'lengths': pose.L.T, 'velocities': vel.Ldot.T, 'accelerations': acc.Lddot.T,
                   'forces': solved.forces,
                   'limb_omega': (vel.omega if improved else vel.omega_perp).transpose(2, 1, 0),
                   'limb_epsilon': (acc.epsilon if improved else acc.epsilon_perp).transpose(2, 1, 0)}
        if not check:
            return outputs, []
        return outputs, self._check(R, pose, vel, acc, normals, solved, omega, epsilon)

    def _check(self, R, pose, vel, acc, normals, solved, omega, epsilon):
        """Every reason a sample of the block cannot be solved, as SampleProblems (block-local samples).

        Each check first builds its mask over the whole block; only a failing one is turned into messages.
        """
        names = self.names
        problems = []

        def report(mask, limb_of, reason):
            """mask (rows, N): one problem per True, row -> limb index through limb_of (None: the platform)."""
            for row, sample in zip(*np.nonzero(mask)):
                limb = None if limb_of is None else names[limb_of[row]]
                problems.append(SampleProblem(int(sample), reason(row, sample), limb))

        L, low, high = pose.L, self._stroke_min[:, None], self._stroke_max[:, None]
        if not _all((L >= self._length_low) & (L <= self._length_high)):
            limbs = np.arange(len(names))
            report(~(L >= 1e-9), limbs, lambda i, s: 'limb length is zero: base and platform points coincide')
            report(L < low - 1e-9, limbs,
                   lambda i, s: f'length {L[i, s]:.6g} m is below its stroke minimum {low[i, 0]:.6g} m')
            report(L > high + 1e-9, limbs,
                   lambda i, s: f'length {L[i, s]:.6g} m is above its stroke maximum {high[i, 0]:.6g} m')

        joints = self.joints
        if joints.joint_limb.size:
            k = constraints.joint_axis_alignment(joints, R, pose)
            if not _all((k >= self._joint_k_low) & (k <= self._joint_k_high)):
                kind = self._joint_kind
                locked = kind['U'] & ~(1.0 - k * k >= GIMBAL_LOCK_TOLERANCE)
                tilted = kind['R'] & ~(np.abs(k) <= POSE_TOLERANCE)
                unwelded = kind['W'] & ~(1.0 - k <= POSE_TOLERANCE)
                at_platform = joints.joint_at_platform

                def angle(j, s):
                    return np.degrees(np.arccos(np.clip(k[j, s], -1.0, 1.0)))

                def end(j):
                    return 'platform' if at_platform[j] else 'base'

                report(locked, joints.joint_limb,
                       lambda j, s: f'the U joint at the {end(j)} is in gimbal lock: its axis is '
                                    f'{min(angle(j, s), 180.0 - angle(j, s)):.3g} deg from the limb axis')
                report(tilted, joints.joint_limb,
                       lambda j, s: f'pose out of reach: the limb must stay perpendicular to the R joint axis at '
                                    f'the {end(j)}, it is {abs(90.0 - angle(j, s)):.3g} deg off')
                report(unwelded, joints.joint_limb,
                       lambda j, s: f'pose out of reach: the limb is welded to the platform along its platform_axis '
                                    f'but is {angle(j, s):.3g} deg off it')

        if normals is not None:
            # Residuals relative to the motion's own scale (angular rates; rates squared for accelerations).
            rate = np.abs(omega).max(0)[0] + np.abs(vel.v_b / L).max(axis=(0, 1))
            accel = np.abs(epsilon).max(0)[0] + np.abs(acc.a_b / L).max(axis=(0, 1)) + rate ** 2
            twist_residual = np.abs(constraints.velocity_residual(joints, normals, vel, omega)).max(0) / rate
            accel_residual = np.abs(constraints.acceleration_residual(
                joints, normals, vel, acc, omega, epsilon)).max(0) / accel
            tolerance = self.motion_tolerance
            bad_twist = twist_residual > tolerance
            bad_accel = (accel_residual > tolerance) & ~bad_twist
            if not _all(~(bad_twist | bad_accel)):
                report(bad_twist[None], None,
                       lambda _, s: f'the twist is not one the mechanism can make: its joints leave the platform '
                                    f'{self.dof} DOF (constraint residual {twist_residual[s]:.3g} of the motion '
                                    f'scale, tolerance {tolerance:g})')
                report(bad_accel[None], None,
                       lambda _, s: f'the acceleration is not one the mechanism can make with this twist '
                                    f'(differentiated constraint residual {accel_residual[s]:.3g} of the motion '
                                    f'scale, tolerance {tolerance:g})')
        regularity = solved.regularity
        if not _all(regularity >= REGULARITY_TOLERANCE):
            report(~(regularity >= REGULARITY_TOLERANCE)[None], None,
                   lambda _, s: f'singular pose: the actuators cannot control the platform here (normalized '
                                f'determinant {regularity[s]:.3g} < {REGULARITY_TOLERANCE:g})')
        return problems

    def _force_breakdown(self, inputs, model):
        """Eq. 39's parts, each from the same pipeline with only its cause switched on (the others zero)."""
        p, q, V, Vd, W_ext = inputs
        zero, none = np.zeros_like(V), np.zeros(3)
        cases = ((zero, Vd, zero, none), (V, zero, zero, none), (zero, zero, zero, self.mechanism.gravity),
                 (zero, zero, W_ext, none))
        parts = []
        with np.errstate(all='ignore'):
            for twist, accel, wrench, gravity in cases:
                forces = np.concatenate([
                    self._evaluate(p[s], q[s], twist[s], accel[s], wrench[s], gravity, model, check=False)[0]['forces']
                    for s in _blocks(len(p))])
                parts.append(forces)
        return parts

    def _condition(self, inputs):
        p, q = inputs[0], inputs[1]
        conditions = []
        for rows in _blocks(len(p)):
            R = quaternion_to_matrix(q[rows]).transpose(1, 2, 0)
            pose = limb_pose(self.geometry, p[rows].T[:, None, :], R)
            J_m = actuator_jacobian(pose)
            if self.joints.has_constraints:
                zero = np.zeros((3, 1, R.shape[-1]))
                vel = limb_velocity(self.geometry, pose, zero, zero)
                normals = constraints.constraint_normals(self.joints, R, pose, vel, zero)
                Z = constraints.constraint_wrenches(self.joints, self.geometry, pose, normals)
                J_B, values = constraints.admissible_twist_basis(Z, self.dof)
                J_D = J_m @ J_B
            else:
                J_D = J_m
            conditions.append(np.linalg.cond(J_D))
        return np.concatenate(conditions)


def _all(mask):
    """mask.all() without the Python-level wrapper: the checks run on every sample of every call."""
    return bool(np.logical_and.reduce(mask, axis=None))


def _blocks(count):
    return [slice(start, start + BLOCK) for start in range(0, count, BLOCK)]


def _offset(problems, start):
    return [SampleProblem(p.sample + start, p.reason, p.limb) for p in problems]
