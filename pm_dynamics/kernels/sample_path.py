"""SamplePath: one sample at a time, through buffers it owns, for a control tick: a trajectory sampled at one time,
projected onto a lower-mobility mechanism's motion (when asked), then solved, each stage by the compiled kernel.

The results are those of `Trajectory.sample_at`, `Manipulator.project` and `Manipulator.solve` (the same equations
in C: src/trajectory_sample.c, pose_project.c, sample.c) without their Python faces, which parse their arguments
and make their arrays on every call: a tick's three stages cost ~6 us in C where those calls cost ~45 us. A sample the
kernel flags is given to those calls, which word the MotionError as always (or solve it, where only the kernel's
screen doubted), so a tick refuses what `solve` refuses, with its words. Without the compiled kernel the path is
those calls.

The buffers: ``row`` (1, 25), one solver.layout.MotionBatch row (position, twist, accel, quaternion, wrench), into
which the sample is written (or the projected sample); a projection's given sample in SampleProjector.given.
"""

import numpy as np

from ..errors import MotionError
from ..motion.so3 import _SERIES, _SMALL_ANGLE
from ..motion.trajectory import Trajectory
from ..solver.layout import COLUMNS, INPUT_ORDER, WIDTH, MotionBatch
from ..solver.pipeline import ResultArrays
from . import extension


def trajectory_sampler():
    """The kernel's TrajectorySampler (Trajectory.sample_into's segments in C), with so3's series constants; None
    without the compiled extension."""
    if extension.module is None:
        return None
    return extension.module.TrajectorySampler(np.ascontiguousarray(_SERIES, dtype=float).ravel(), _SMALL_ANGLE)


def _row_views(row):
    """{field: view} of the one-sample row (1, WIDTH)."""
    return {name: row[0, columns] for name, columns in COLUMNS.items()}


class SampleProjector:
    """Samples projected one after the other onto the mechanism's motion with the independent coordinates of each
    (Manipulator.project), each from the last one's solution, the first from home_pose. A sample that does not
    project so is tried once more from home_pose (the input may have jumped: a new trajectory, a stream after a
    pause) before it is refused with Manipulator.project's MotionError from home_pose.

    Write the sample into ``given`` (position (3,), quaternion (4,), twist (6,), accel (6,)), then `project`: the
    projected motion is written into ``projected`` (the same four; ``outputs``, or arrays of its own)."""

    def __init__(self, manipulator, tolerance, outputs=None):
        self.manipulator, self.tolerance = manipulator, float(tolerance)
        self.given = (np.zeros(3), np.zeros(4), np.zeros(6), np.zeros(6))
        self.projected = outputs or (np.zeros(3), np.zeros(4), np.zeros(6), np.zeros(6))
        self.solver = manipulator.pose_solver
        if self.solver.names is None:       # no independent_coordinates: project's ConfigError says so
            manipulator.project(*self.given, self.tolerance)
        self.kernel = self.solver.kernel           # kernels.CompiledPose, or None: Manipulator.project each time
        self.last = None                           # without the kernel: the last PoseSolution
        if self.kernel is not None:
            self.home = self._state(None)
            self.state = self.home.copy()          # where the next sample continues from (the kernel updates it)
            self.distance = np.empty(2)
            # The kernel's call from the state, bound once (a tick pays for every lookup, on cold caches).
            self.rest = (*self.projected, np.empty(6), np.empty(6), np.empty(6), self.distance,
                         np.empty(1, np.int32))
            self.from_state = (*self.given, self.state) + self.rest

    def _state(self, guess):
        start = self.solver.start(guess, 'complete')
        return self.kernel.state(start.coordinates, start.rotation, start.known, start.sensitivity)

    def project(self):
        """Project ``given`` into ``projected``; raises MotionError."""
        if self.kernel is None:
            solution = self._projected()
        elif self._within(self.kernel.project_into(*self.from_state)):
            return
        else:
            home = self.home.copy()
            if self._within(self.kernel.project_into(*self.given, home, *self.rest)):
                self.state[:] = home
                return
            # Not from home_pose either: the library words it (or projects it, where only the kernel's screens
            # doubted); the state stays the last good sample's.
            solution = self.manipulator.project(*self.given, self.tolerance, None)
            self.state[:] = self._state(solution)
        for array, values in zip(self.projected, (solution.position, solution.quaternion, solution.twist,
                                                  solution.accel)):
            array[:] = values

    def _within(self, flagged):
        """Whether the kernel's projection (``flagged`` samples: 0 or 1) is within the tolerance."""
        distance, tolerance = self.distance, self.tolerance
        return not flagged and distance[0] <= tolerance and distance[1] <= tolerance

    def _projected(self):
        try:
            solution = self.manipulator.project(*self.given, self.tolerance, self.last)
        except MotionError:
            if self.last is None:
                raise
            solution = self.manipulator.project(*self.given, self.tolerance, None)     # from home_pose
        self.last = solution
        return solution


class SamplePath:
    """The tick's path of `manipulator` (a Manipulator); with ``projection_tolerance`` (m, rad) its trajectory
    samples can be projected (a lower-mobility mechanism with independent_coordinates: SampleProjector)."""

    def __init__(self, manipulator, projection_tolerance=None):
        self.manipulator, self.kernel = manipulator, manipulator.kernel
        self.row = np.zeros((1, WIDTH))
        self.fields = _row_views(self.row)
        self.motion = tuple(self.fields[name] for name in ('position', 'quaternion', 'twist', 'accel'))
        self.batch = MotionBatch(self.row)
        self.loaded = False        # whether the row's wrench is not zero
        # solve_into's call, bound once (a tick pays for every attribute it looks up, on cold caches):
        # the kernel's own call, its other outputs, whether the improved model is meant by each model name.
        self.solve_arrays = None if self.kernel is None else self.kernel.solve_arrays
        into = None if self.kernel is None else self.kernel.outputs(1)
        self.other_outputs = None if into is None else (into.accelerations, into.limb_omega, into.limb_epsilon,
                                                        into.status)
        configured = manipulator.limb_model(None)
        self.improved = {None: configured == 'improved', 'improved': True, 'classical': False}
        self.force_limited = manipulator.model.bounds.force_limited
        self.sampler = trajectory_sampler() if self.kernel is not None else None
        self.projector = (None if projection_tolerance is None
                          else SampleProjector(manipulator, projection_tolerance, self.motion))

    def sample(self, source, t, project=False):
        """Write `source`'s sample at time t (s) into the row: a Trajectory's (Trajectory.sample_into), or what
        source.sample_at(t) gives (position, quaternion, twist, accel) for anything else; projected first if
        ``project`` (and a projection_tolerance was given: else ValueError). Raises MotionError as project does."""
        if project and self.projector is None:
            raise ValueError('this SamplePath projects nothing: make it with a projection_tolerance')
        projector = self.projector if project else None
        into = self.motion if projector is None else projector.given
        if isinstance(source, Trajectory):
            source.sample_into(t, *into, self.sampler)
        else:
            for array, values in zip(into, source.sample_at(t)):
                array[:] = values
        if projector is not None:
            projector.project()

    def solve(self, wrench=None, model=None):
        """Manipulator.solve of the row's sample, loaded by ``wrench`` (6,) or None (zero); ``model`` as for solve.
        Returns the SolveResult of one sample; raises MotionError (ForceLimitError included) as solve does."""
        self._load(wrench)
        model = self.manipulator.limb_model(model)
        if self.kernel is not None:
            out = self.kernel.outputs(1)
            if not self.kernel.solve_into(self.batch, model == 'improved', out):
                arrays = ResultArrays(out.lengths, out.velocities, out.accelerations, out.forces, out.limb_omega,
                                      out.limb_epsilon)
                return self.manipulator.solve_result(MotionBatch(self.row.copy()), model, True, arrays)
        return self.result_of(self.row.copy(), model)      # the kernel flagged it (solve words it), or no kernel

    def solve_into(self, lengths, velocities, forces, wrench=None, model=None):
        """`solve` of the row's sample without its SolveResult: the lengths (m), length rates (m/s) and rigid-body
        forces (N) written into these float64 (n,) arrays (views of a message's bytes, say), by the kernel straight
        (its screens passed: every output finite). Raises MotionError as solve does; ValueError for a mechanism with
        force_limits, whose policy needs the whole result (use `solve`)."""
        if self.force_limited:
            raise ValueError('force_limits are configured: solve_into cannot apply them, use solve')
        improved = self.improved.get(model)
        if improved is None:
            self.manipulator.limb_model(model)          # its ValueError
        self._load(wrench)
        if self.solve_arrays is not None:
            accelerations, limb_omega, limb_epsilon, status = self.other_outputs
            if not self.solve_arrays(self.row, improved, lengths, velocities, accelerations, forces, limb_omega,
                                     limb_epsilon, status):
                return
        result = self.result_of(self.row.copy(), model)     # solve words it, or solves what only the kernel doubted
        lengths[:], velocities[:], forces[:] = result.lengths, result.velocities, result.forces

    def _load(self, wrench):
        """The row's wrench: ``wrench`` (6,), or zero for None (not rewritten while it stays zero: most ticks)."""
        if wrench is not None:
            self.fields['wrench'][:] = wrench
            self.loaded = True
        elif self.loaded:
            self.fields['wrench'][:] = 0.0
            self.loaded = False

    @staticmethod
    def pose_of(row):
        """(position (3,), quaternion (4,)) of a row (views)."""
        return row[0, COLUMNS['position']], row[0, COLUMNS['quaternion']]

    def result_of(self, row, model=None):
        """The SolveResult of a sample this path took: ``row`` a copy of its `row` then (Manipulator.solve, which
        words a MotionError as always)."""
        fields = _row_views(row)
        return self.manipulator.solve(*(fields[name] for name in INPUT_ORDER), model=model)
