"""Lower-mobility mechanisms in the node: its input projected onto the mechanism's motion.

A mechanism of fewer than 6 DOF with ``independent_coordinates`` follows the motion of the independent coordinates of
what it is sent: their values, rates and accelerations are taken from the given motion and the other coordinates
completed from the joints (models.md, "Pose coordinates and lower-mobility motion"; Manipulator.project). So cubic and
linear trajectories and pose streams, whose interpolated or estimated motion is in general not one its joints allow,
can be followed. It is done

- at a trajectory's intake (intake.checked_trajectory), in batches continued from sample to sample
  (`projected_probe`): the motion the ticks will sample at its points and halfway between them, interpolated from
  the points as they were sent (linear, cubic or quintic: trajectory.py), then projected;
- at every tick, on the sampled motion of the trajectory (kernels.SamplePath), and at the receipt of every stream
  sample (`StreamProjection`): each from the previous one's solution (kernels.SampleProjector).

So the node follows the independent coordinates of the trajectory it was sent, interpolated as for any mechanism.

A pose farther from its projection than ``projection_tolerance`` (m for the platform origin, rad for the orientation)
is refused: the trajectory naming the point, the tick (nothing published), the stream sample at its receipt.
Mechanisms without ``independent_coordinates`` (and 6-DOF ones, whose every motion is one they make) take their
input as it is.
"""

from dataclasses import replace

import numpy as np

from ..errors import MotionError
from ..kernels import SampleProjector


def projects(manipulator):
    """Whether the input of `manipulator`'s node is projected: fewer than 6 DOF and independent_coordinates."""
    mechanism = manipulator.mechanism
    return mechanism.constrained and bool(mechanism.independent_coordinates)


def reason(err):
    """The problems of a MotionError of one sample, on one line."""
    return '; '.join(f'limb {problem.limb}: {problem.reason}' if problem.limb else problem.reason
                     for problem in err.problems)


class StreamProjection:
    """Stream samples projected at their receipt, each from the last one's solution (kernels.SampleProjector: the
    ticks' projection); raises ValueError with the reason (streams.PoseStreams.project)."""

    def __init__(self, manipulator, tolerance):
        self.projector = SampleProjector(manipulator, tolerance)

    def __call__(self, position, quaternion, twist, accel):
        """(position (3,), quaternion (4,), twist (6,), accel (6,)) of the projected motion of one sample, arrays."""
        for array, values in zip(self.projector.given, (position, quaternion, twist, accel)):
            array[:] = values
        try:
            self.projector.project()
        except MotionError as err:
            raise ValueError(reason(err)) from None
        return tuple(array.copy() for array in self.projector.projected)


def set_up(node, tolerance):
    """Set node.projection_tolerance (m, rad; read by its intake) to ``tolerance`` and project its ticks' and
    streams' samples when its mechanism `projects`; else node.projection_tolerance is None: input taken as it is."""
    node.projection_tolerance = tolerance if projects(node.manipulator) else None
    if node.projection_tolerance is not None:
        node.tick.path, node.tick.projects = node.manipulator.sample_path(tolerance), True
        node.streams.project = StreamProjection(node.manipulator, tolerance)


def projected_probe(motion, lo, count, manipulator, tolerance, guesses):
    """`motion` projected: the samples lo .. lo + N - 1 of intake.checked_trajectory's probe (the times of its
    `count` points, then the times halfway between them). The points are projected each from the one before, the
    first from home_pose; the times between them likewise, the first from the first point's projection: the runs
    continue from ``guesses`` [points', halfway's] (None or what Manipulator.project takes; updated). Raises
    MotionError numbering the samples of the probe."""
    split = min(max(count - lo, 0), motion.t.size)
    parts = []
    for run, rows in enumerate((slice(0, split), slice(split, motion.t.size))):
        if rows.stop == rows.start:
            continue
        try:
            solution = manipulator.project(motion.position[rows], motion.quaternion[rows], motion.twist[rows],
                                           motion.accel[rows], tolerance, guesses[run])
        except MotionError as err:
            raise MotionError([replace(problem, sample=problem.sample + lo + rows.start) for problem in err.problems],
                              lo + motion.t.size) from None
        if guesses[1] is None and run == 0:
            guesses[1] = solution.coordinates[0]
        guesses[run] = solution
        parts.append(solution)
    return replace(motion, **{name: np.concatenate([getattr(part, name) for part in parts])
                              for name in ('position', 'quaternion', 'twist', 'accel')})
