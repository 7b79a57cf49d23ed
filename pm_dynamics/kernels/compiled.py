"""CompiledKernel: one mechanism packed once, then any number of samples solved in C into preallocated arrays.

The kernel computes what `Manipulator.solve` computes (lengths, rates, accelerations, forces, limb omega and
eps, either model) and, per sample, a `Status` of the screens that failed instead of raising: `result_arrays`
has the numpy pipeline word the MotionError. The samples are the rows of a solver.layout.MotionBatch (one
contiguous (N, 25) array); a batch of RELEASE_GIL_SAMPLES samples or more runs without the GIL.
"""

import numpy as np

from ..errors import MotionError, SampleProblem
from ..solver import pipeline
from . import extension
from .pack import pack_model
from .status import Status


class KernelOutputs:
    """Preallocated outputs of ``samples`` samples of ``limbs`` limbs, in the order of the limbs' names:
    lengths, velocities, accelerations, forces (N, n) float64; limb_omega, limb_epsilon (N, n, 3) float64;
    status (N,) int32 (Status bits, 0 where the sample was solved; a flagged sample's outputs are zero)."""

    __slots__ = ('lengths', 'velocities', 'accelerations', 'forces', 'limb_omega', 'limb_epsilon', 'status')

    def __init__(self, samples, limbs):
        for name in self.__slots__[:4]:
            setattr(self, name, np.zeros((samples, limbs)))
        self.limb_omega = np.zeros((samples, limbs, 3))
        self.limb_epsilon = np.zeros((samples, limbs, 3))
        self.status = np.zeros(samples, np.int32)

    def problems(self):
        """{sample: Status} of the samples that were not solved."""
        return {int(sample): Status(int(self.status[sample])) for sample in np.flatnonzero(self.status)}


class CompiledKernel:
    """The compiled inverse dynamics of one mechanism, from its model (solver.model.MechanismModel; models.md
    conventions, SI, base frame)."""

    def __init__(self, model):
        if extension.module is None:
            raise RuntimeError(f'the compiled kernel is not available ({extension.problem})')
        self.model = model
        self.pack = pack_model(model, extension.module.layout())
        # The kernel's own call on arrays: solve_arrays(motion (N, 25), improved, lengths, velocities,
        # accelerations, forces, limb_omega, limb_epsilon, status) -> how many samples have a status (src/module.c).
        self.solve_arrays = extension.module.Kernel(self.pack.reals, self.pack.ints).solve
        self.limb_count = len(model.mechanism.limbs)

    def outputs(self, samples):
        """Preallocated outputs for ``samples`` samples (reuse them from call to call)."""
        return KernelOutputs(samples, self.limb_count)

    def result_arrays(self, batch, limb_model='improved'):
        """pipeline.ResultArrays of every sample of a MotionBatch, as pipeline.result_arrays gives them: the kernel's,
        but for the samples it flags, which the numpy pipeline solves (a sample only the kernel's screen doubted)
        or names in its MotionError."""
        out = self.outputs(len(batch.values))
        if self.solve_into(batch, limb_model == 'improved', out):
            flagged = np.flatnonzero(out.status)
            arrays, problems = pipeline.solve(self.model, batch[flagged], limb_model)
            if problems:
                raise MotionError([SampleProblem(int(flagged[p.sample]), p.reason, p.limb) for p in problems],
                                  len(batch.values))
            for name, values in zip(arrays._fields, arrays):
                getattr(out, name)[flagged] = values
        return pipeline.ResultArrays(out.lengths, out.velocities, out.accelerations, out.forces, out.limb_omega,
                                     out.limb_epsilon)

    def solve_into(self, batch, improved, out):
        """Solve the N samples of a solver.layout.MotionBatch into ``out`` (KernelOutputs of N samples); returns how
        many were not solved. ``improved``: the improved limb model, else the classical one. The quaternion is
        normalized as the numpy pipeline does it."""
        return self.solve_arrays(batch.values, improved, out.lengths, out.velocities, out.accelerations, out.forces,
                           out.limb_omega, out.limb_epsilon, out.status)
