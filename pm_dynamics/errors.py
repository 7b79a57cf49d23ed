"""Errors the package raises: one for configuration, one for motion samples."""

from dataclasses import dataclass


class ConfigError(ValueError):
    """A mechanism parameter is missing or invalid.

    ``parameter`` is the dotted ROS 2 parameter name (``limbs.l1.base_axis``), so the message reads
    the same in a parameter file, on the command line and in the node's log.
    """

    def __init__(self, parameter, reason):
        self.parameter = parameter
        self.reason = reason
        super().__init__(f'{parameter}: {reason}')


@dataclass(frozen=True)
class SampleProblem:
    """Why one sample of a motion cannot be solved. ``limb`` is None for platform-level problems."""

    sample: int
    reason: str
    limb: str = None

    def __str__(self):
        where = f'sample {self.sample}' + (f', limb {self.limb}' if self.limb else '')
        return f'{where}: {self.reason}'


class MotionError(ValueError):
    """Some samples of a motion are invalid; ``problems`` lists every one of them, in sample order."""

    MAX_LISTED = 10

    def __init__(self, problems, n_samples):
        self.problems = sorted(problems, key=lambda p: (p.sample, p.limb or ''))
        self.n_samples = n_samples
        self.bad_samples = sorted({p.sample for p in self.problems})
        listed = '\n  '.join(str(p) for p in self.problems[:self.MAX_LISTED])
        more = len(self.problems) - self.MAX_LISTED
        tail = f'\n  ... and {more} more (MotionError.problems has them all)' if more > 0 else ''
        super().__init__(f'{len(self.bad_samples)} of {n_samples} samples cannot be solved:\n  {listed}{tail}')
