"""Manipulator: a mechanism and its inverse dynamics, solved for one sample or a batch of samples.

The thin face of the library (models.md conventions: SI units, base frame, quaternions xyzw). It holds the
mechanism's model (solver.model, built once) and solves the samples with one of two backends that give the same
results: the compiled kernel (pm_dynamics.kernels, the fast path, when the extension was built) or the numpy
pipeline (solver.pipeline, the readable specification). Either way a sample that cannot be solved is worded by the
numpy checks (solver.checks): the kernel only flags it.
"""

from dataclasses import dataclass
from functools import cached_property
from os import PathLike
from typing import Optional, Union

import numpy as np
from numpy.typing import ArrayLike

from . import kernels
from .errors import ForceLimitError, MotionError
from .model import DEFAULT_NODE_NAME, MODELS, Mechanism
from .model.configuration import parse_configuration
from .model.parameter_file import read_parameter_file
from .solver import actuators, pipeline, regressor
from .solver.layout import MotionBatch
from .solver.model import build_model
from .tolerances import DEFAULT_MOTION_TOLERANCE, DEFAULT_PROJECTION_TOLERANCE


@dataclass(frozen=True)
class ForceBreakdown:
    """Eq. 39, F = D Vdot + H V + G + E: the inertial, velocity (Coriolis/centrifugal), gravity and external-load
    parts of the rigid-body forces (N), shaped like the forces and summing to them; then the actuator model's
    parts (solver.actuators), friction F_f and rotor F_r (the rotor's reflected inertia: the drive's own inertia,
    kept apart from the mechanism's D and H), zero where not configured: all six sum to the actuator force."""

    inertial: np.ndarray
    velocity: np.ndarray
    gravity: np.ndarray
    external: np.ndarray
    friction: np.ndarray = None
    rotor: np.ndarray = None


class SolveResult:
    """Per-sample results, (n,) or (N, n) arrays in the order of the limbs' names (limb vectors: (..., n, 3)):
    ``lengths`` (m), ``velocities`` (m/s), ``accelerations`` (m/s^2), ``forces`` (N, > 0 extends the limb),
    ``limb_omega`` (rad/s), ``limb_epsilon`` (rad/s^2, base frame).

    ``actuator_force`` (N: forces + friction + rotor, what the drive produces; ``forces`` itself when neither is
    configured), ``motor_torque`` (N m, None without transmissions), ``breakdown`` (ForceBreakdown) and
    ``condition`` (of J_D) are computed on first access, so ``solve`` pays for none of them. With force_limits and
    force_limit_policy 'clamp', ``forces`` and ``actuator_force`` are held at the limits and ``saturated`` (bool,
    shaped like them) says where; the breakdown's parts then sum to the values before clamping.
    """

    def __init__(self, manipulator, batch, model, single, arrays, limited=None):
        self._manipulator, self._single = manipulator, single
        self._inputs = batch        # quaternions normalized only when the numpy path needs them (_batch)
        self.model = model
        self.names = manipulator.names
        if single:
            arrays = [value[0] for value in arrays]
        (self.lengths, self.velocities, self.accelerations, self.forces, self.limb_omega,
         self.limb_epsilon) = arrays
        self.saturated = None   # force_limit_policy 'clamp': where a force was held at its limit; else None
        if limited is not None:   # the force limits needed the actuator terms already (actuators.ForceLimited)
            self.forces = self._per_sample(limited.forces)
            self._actuator = actuators.ActuatorForces(*(self._per_sample(part) if np.ndim(part) else part
                                                        for part in limited.actuator))
            self.saturated = None if limited.saturated is None else self._per_sample(limited.saturated)

    def _per_sample(self, value):
        return value[0] if self._single else value

    @cached_property
    def _batch(self):
        return self._inputs.normalized()

    @cached_property
    def _actuator(self):
        return actuators.actuator_forces(self._manipulator.model.actuators, self.forces, self.velocities,
                                         self.accelerations)

    @property
    def actuator_force(self):
        """Rigid body + friction + rotor (N), what the drive must produce (solver.actuators)."""
        return self._actuator.actuator_force

    @property
    def motor_torque(self):
        """The motor torque of every limb's screw drive (N m), the efficiency rule of solver.actuators; None unless
        transmissions are configured."""
        return self._actuator.motor_torque

    @cached_property
    def breakdown(self):
        parts = pipeline.force_breakdown(self._manipulator.model, self._batch, self.model)
        extra = [np.zeros(self.forces.shape) + part for part in self._actuator[:2]]
        return ForceBreakdown(*(self._per_sample(part) for part in parts), *extra)

    @cached_property
    def condition(self):
        """Condition number (2-norm) of J_D = J_m J_B, J_B an orthonormal basis of the allowed twists."""
        return self._per_sample(pipeline.condition_numbers(self._manipulator.model, self._batch))


class Manipulator:
    """A parallel manipulator's inverse dynamics (models.md conventions: SI, base frame, xyzw quaternions).

    ``backend``: 'compiled' (the kernel; needs the extension), 'numpy' (the pipeline), or None: the kernel when it
    is available. The attribute says which one solves.
    """

    BACKENDS = ('compiled', 'numpy')

    def __init__(self, mechanism: Mechanism, motion_tolerance: float = DEFAULT_MOTION_TOLERANCE,
                 backend: Optional[str] = None):
        self.mechanism = mechanism
        self.motion_tolerance = float(motion_tolerance)
        self.model = build_model(mechanism, self.motion_tolerance)
        if backend is None:
            backend = 'compiled' if kernels.available else 'numpy'
        if backend not in self.BACKENDS:
            raise ValueError(f'backend must be one of {list(self.BACKENDS)} or None, got {backend!r}')
        self.kernel = kernels.CompiledKernel(self.model) if backend == 'compiled' else None
        self.backend = backend
        self.configuration = None      # the model.configuration.Configuration it was read from (from_parameters)
        self._regressor_model = None   # built by the first regressor call
        self._pose_solver = None
        if mechanism.home_pose is not None or (mechanism.constrained and mechanism.independent_coordinates):
            self._pose()   # configured: check home_pose and independent_coordinates now (ConfigError)

    @classmethod
    def from_parameters(cls, params: dict, backend: Optional[str] = None, shared=frozenset()) -> 'Manipulator':
        """From a flat ``{dotted name: value}`` dict, checked against the whole schema (model.configuration: the
        node's settings too; ``shared``: names from shared wildcard sections, ignored when outside the schema);
        ``motion_tolerance`` is optional (relative, default 1e-6). ``configuration`` keeps what was read."""
        configuration = parse_configuration(params, shared)
        manipulator = cls(configuration.mechanism, configuration.motion_tolerance, backend)
        manipulator.configuration = configuration
        return manipulator

    @classmethod
    def from_yaml(cls, path: Union[str, PathLike], node_name: str = DEFAULT_NODE_NAME,
                  backend: Optional[str] = None) -> 'Manipulator':
        """From a ROS 2 parameter file (the section of ``node_name``, or ``/**``); ``configuration.ignored`` lists
        the shared parameters outside the schema it ignored."""
        found = read_parameter_file(path, node_name)
        return cls.from_parameters(found.values, backend, found.shared)

    @property
    def names(self):
        """The actuators' names, in the order of every output."""
        return self.model.names

    @property
    def dof(self):
        """The platform's degrees of freedom (one per actuator)."""
        return self.model.dof

    def solve(self, position: ArrayLike, quaternion: ArrayLike, twist: ArrayLike, accel: ArrayLike,
              wrench: Optional[ArrayLike] = None, model: Optional[str] = None) -> SolveResult:
        """Actuator forces and limb motion for platform motion samples (models.md conventions).

        Parameters
        ----------
        position : (3,) or (N, 3) array, m — the platform origin o' in the base frame.
        quaternion : (4,) or (N, 4) array — the platform's orientation, x, y, z, w (normalized here if |q| is
            within 1e-3 of 1).
        twist : (6,) or (N, 6) array — [v, omega] of the platform origin, m/s and rad/s, base frame.
        accel : (6,) or (N, 6) array — [a, epsilon] (the ordinary acceleration of o', d omega / dt), m/s^2, rad/s^2.
        wrench : (6,) or (N, 6) array, optional — external [F, T] on the platform at o', N and N m (default zero;
            a (6,) wrench loads every sample of a batch).
        model : 'improved' or 'classical', optional — the limb kinematics model (default: the configured one).

        Returns
        -------
        SolveResult — (n,) arrays for one sample, (N, n) for N.

        Raises
        ------
        MotionError — listing every sample that cannot be solved, and why (ForceLimitError, a MotionError: the
        samples solve but some force is beyond its force_limits, policy 'reject'). ValueError — wrong shapes or
        model.
        """
        model = self.limb_model(model)
        batch, single = MotionBatch.from_arrays(position, quaternion, twist, accel, wrench)
        arrays = (self.kernel.result_arrays(batch, model) if self.kernel is not None
                  else pipeline.result_arrays(self.model, batch, model))
        return self.solve_result(batch, model, single, arrays)

    def solve_result(self, batch, model, single, arrays):
        """The SolveResult of a MotionBatch's solved pipeline.ResultArrays, the force_limits applied (a
        ForceLimitError under force_limit_policy 'reject'): how solve and kernels.SamplePath end."""
        limited = None
        if self.model.bounds.force_limited:
            limited = actuators.force_limited(self.model, arrays)
            if limited.problems:
                raise ForceLimitError(limited.problems, len(arrays.forces))
        return SolveResult(self, batch, model, single, arrays, limited)

    def sample_path(self, projection_tolerance=None):
        """A kernels.SamplePath: one sample at a time, sampled, projected (with ``projection_tolerance``, m and rad:
        a mechanism with independent_coordinates) and solved in buffers it owns, what a control tick uses; the
        results and errors of Trajectory.sample_at, project and solve."""
        return kernels.SamplePath(self, projection_tolerance)

    def complete(self, independent: ArrayLike, rates: ArrayLike, accelerations: ArrayLike, guess=None):
        """Platform motion from the ``independent_coordinates`` (pm_dynamics.pose.completion): the configured
        coordinates (m or rad), their rates and accelerations, (n,) or (N, n) each, in the configured order.
        ``guess``: None (start from home_pose), pose coordinates (6,), or the previous PoseSolution (continued from).
        Returns a PoseSolution (position, quaternion, twist, accel; the six pose coordinates, their rates and
        accelerations); raises MotionError naming every sample it cannot complete."""
        return self._pose().complete(independent, rates, accelerations, guess)

    def project(self, position: ArrayLike, quaternion: ArrayLike, twist: ArrayLike, accel: ArrayLike,
                tolerance: float = DEFAULT_PROJECTION_TOLERANCE, guess=None):
        """The motion this mechanism makes with the independent coordinates, rates and accelerations of a given
        platform motion (pm_dynamics.pose.projection): for input that is near the mechanism's motion but not on
        it (an interpolated or streamed pose).

        position (3,) or (N, 3), quaternion (4,) / (N, 4), twist, accel (6,) / (N, 6), as `solve` takes them;
        ``tolerance``: the largest distance allowed from a given pose to its projection, in m for the platform
        origin and in rad for its rotation; ``guess`` as for `complete`. Returns the PoseSolution of the projected
        motion with ``distance`` [m, rad] per sample. Raises MotionError naming every sample beyond the tolerance or
        that cannot be completed.
        """
        return self._pose().project(position, quaternion, twist, accel, tolerance, guess)

    def forward_kinematics(self, lengths: ArrayLike, rates: Optional[ArrayLike] = None,
                           accelerations: Optional[ArrayLike] = None, guess=None):
        """Platform pose from actuator lengths (n,) or (N, n) (m), and its twist and acceleration from their rates
        and accelerations when given: a PoseSolution with ``branch`` (+1: home_pose's assembly mode). ``guess`` as
        for `complete`. Raises MotionError naming every sample it cannot solve (pm_dynamics.pose.forward)."""
        return self._pose().forward_kinematics(lengths, rates, accelerations, guess)

    @property
    def home_pose(self):
        """The home pose coordinates [x, y, z, rx, ry, rz] (6,) (m, rad): ``home_pose``, or the default home
        (pm_dynamics.pose.home); ConfigError if there is none the mechanism takes."""
        return self._pose().home.copy()

    @property
    def pose_solver(self):
        """The pose.PoseSolver of complete, project and forward_kinematics (set up on first use)."""
        return self._pose()

    def _pose(self):
        """The PoseSolver, set up on first use (pm_dynamics.pose)."""
        if self._pose_solver is None:
            from .pose import PoseSolver   # not before it is needed: solve alone does not pay for its set-up
            self._pose_solver = PoseSolver(self)
        return self._pose_solver

    def regressor(self, position, quaternion, twist, accel, model=None):
        """The regressor Y: ``actuator_force = Y theta`` for the standard parameters theta
        (model.standard_parameters: each body's mass, first moments, inertia about its frame's origin, then each
        actuator's friction coefficients and rotor inertia; ``standard_parameters(mechanism)`` is the configured
        theta). Arguments as `solve` (no external wrench: it is not a parameter). Returns (n, p) for one sample,
        (N n, p) for N (row s n + i: limb i at sample s); raises MotionError as `solve` does (solver.regressor)."""
        model = self.limb_model(model)
        batch, _ = MotionBatch.from_arrays(position, quaternion, twist, accel)
        if self._regressor_model is None:
            self._regressor_model = regressor.regressor_model(self.model)
        Y, problems = regressor.regressor(self._regressor_model, batch, model)
        if problems:
            raise MotionError(problems, len(batch))
        return Y

    def limb_model(self, model):
        """The limb kinematics model asked for (None: the configured one); ValueError for another name."""
        model = self.mechanism.model if model is None else model
        if model not in MODELS:
            raise ValueError(f'model must be one of {list(MODELS)}, got {model!r}')
        return model
