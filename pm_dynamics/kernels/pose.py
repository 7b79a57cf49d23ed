"""CompiledPose: a mechanism's completion, forward kinematics and projection in C, for one sample or a batch.

The kernel computes what pm_dynamics.pose's completion, forward kinematics and projection compute, sample after
sample, each continued from the previous one solved, and flags (`PoseStatus`) every sample they would refuse
instead of raising: the caller words the MotionError through the numpy pose solver. Where a call continues from is a flat `state`
(POSE_STATE_FIELDS of the extension: coordinates, rotation, known, sensitivity, predictor, basis), updated in place
to the last sample solved. A batch of RELEASE_GIL_SAMPLES samples or more runs without the GIL.
"""

import numpy as np

from . import extension
from .pose_pack import pack_pose
from .status import PoseStatus


class PoseOutputs:
    """One call's results, (N, k) arrays for N samples or (k,) for a single one: position, quaternion, twist,
    accel, coordinates, rates, accelerations, distance (projection) (float64; None where not computed), branch (int,
    forward kinematics),
    status (N,) int32 (PoseStatus bits; a flagged sample's outputs are zero), flagged (how many) and state (where
    the next call continues)."""

    __slots__ = ('position', 'quaternion', 'twist', 'accel', 'coordinates', 'rates', 'accelerations', 'distance',
                 'branch', 'status', 'flagged', 'state')

    def problems(self):
        """{sample: PoseStatus} of the samples that were not solved."""
        return {int(sample): PoseStatus(int(self.status[sample])) for sample in np.flatnonzero(self.status)}


class CompiledPose:
    """The compiled pose solver of one mechanism: its CompiledKernel's pack and a pose.PoseSolver's constants
    (pose_pack)."""

    def __init__(self, kernel, solver):
        if extension.module is None:
            raise RuntimeError(f'the compiled kernel is not available ({extension.problem})')
        self.pack = pack_pose(solver)
        compiled = extension.module.PoseKernel(kernel.pack.reals, kernel.pack.ints, self.pack.reals, self.pack.ints)
        self._complete, self._forward, self._project = compiled.complete, compiled.forward, compiled.project
        # The kernel's own call, into the caller's arrays (src/pose_module.c; SamplePath's tick path).
        self.project_into = compiled.project
        self.limb_count = kernel.limb_count
        self.dependent_count = int(self.pack.field('dependent_count')[0])
        self.state_width = extension.module.POSE_STATE_WIDTH
        self.fields, offset = {}, 0
        for name, width in extension.module.POSE_STATE_FIELDS:
            self.fields[name] = slice(offset, offset + width)
            offset += width

    def state(self, coordinates, rotation, known=None, sensitivity=None):
        """A flat start (float64 (state_width,)) at pose coordinates (6,) and R (3, 3), with the predictor's known
        values (n,) and sensitivity ((m or 6), n) when both are given."""
        state = np.zeros(self.state_width)
        state[self.fields['coordinates']] = coordinates
        state[self.fields['rotation']] = np.ravel(rotation)
        if known is not None and sensitivity is not None:
            state[self.fields['known']][:len(known)] = known
            flat = np.ravel(sensitivity)
            state[self.fields['sensitivity']][:flat.size] = flat
            state[self.fields['predictor']] = 1.0
        return state

    def state_parts(self, state, rows):
        """Views (position (3,), rotation (3, 3), coordinates (6,), known (n,), sensitivity (rows, n)) of a state."""
        n, coordinates = self.limb_count, state[self.fields['coordinates']]
        sensitivity = state[self.fields['sensitivity']][:rows * n].reshape(rows, n)
        return (coordinates[:3], state[self.fields['rotation']].reshape(3, 3), coordinates,
                state[self.fields['known']][:n], sensitivity)

    def complete(self, independent, rates, accelerations, state, single):
        """Completion of the samples (N, n) from ``state`` (updated in place); PoseOutputs."""
        out = _outputs(len(independent), single, True, True)
        out.rates, out.accelerations = np.empty(out.twist.shape), np.empty(out.twist.shape)
        out.flagged = self._complete(_contiguous(independent), _contiguous(rates), _contiguous(accelerations), state,
                                     out.position, out.quaternion, out.twist, out.accel, out.coordinates, out.rates,
                                     out.accelerations, out.status)
        out.state = state
        return out

    def project(self, position, quaternion, twist, accel, state, single):
        """Projection of the samples ((N, 3), (N, 4), (N, 6), (N, 6)) from ``state`` (updated in place); PoseOutputs
        with ``distance`` (N, 2) or (2,)."""
        out = _outputs(len(position), single, True, True)
        out.rates, out.accelerations = np.empty(out.twist.shape), np.empty(out.twist.shape)
        out.distance = np.empty(out.position.shape[:-1] + (2,))
        out.flagged = self._project(_contiguous(position), _contiguous(quaternion), _contiguous(twist),
                                    _contiguous(accel), state, out.position, out.quaternion, out.twist, out.accel,
                                    out.coordinates, out.rates, out.accelerations, out.distance, out.status)
        out.state = state
        return out

    def forward(self, lengths, rates, accelerations, state, single):
        """Forward kinematics of the samples (N, n) (rates, accelerations None when not given) from ``state``
        (updated in place); PoseOutputs."""
        out = _outputs(len(lengths), single, rates is not None, accelerations is not None)
        branch = np.empty(len(lengths), np.int32)
        out.flagged = self._forward(_contiguous(lengths), _contiguous(rates), _contiguous(accelerations), state,
                                    out.position, out.quaternion, out.twist, out.accel, out.coordinates, branch,
                                    out.status)
        out.branch = branch.astype(int)[0] if single else branch.astype(int)
        out.state = state
        return out


def _outputs(count, single, twist, accel):
    """PoseOutputs with position, quaternion, coordinates, status and (if asked for) twist and accel allocated."""
    out = PoseOutputs()
    shape = () if single else (count,)
    out.position, out.quaternion = np.empty(shape + (3,)), np.empty(shape + (4,))
    out.coordinates = np.empty(shape + (6,))
    out.twist = np.empty(shape + (6,)) if twist else None
    out.accel = np.empty(shape + (6,)) if accel else None
    out.rates = out.accelerations = out.distance = out.branch = None
    out.status = np.empty(count, np.int32)
    return out


def _contiguous(array):
    """The array as the kernel reads it (C-contiguous float64; a copy only if it is not), or None."""
    return None if array is None else np.ascontiguousarray(array, dtype=float)
