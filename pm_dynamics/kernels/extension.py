"""The compiled extension `_kernel`, if it is importable and was built from these sources.

``module`` is the extension or None; ``problem`` says why it is None. A build whose status flags differ from
status.Status or status.PoseStatus, whose motion row differs from solver.layout.FIELDS, whose trajectory segment
differs from motion.trajectory.SEGMENT_WIDTH, or whose sources' digest differs from the sources beside it
(kernels/sources.py), is stale (sources changed since the install) and is not used.
"""

from ..motion.trajectory import SEGMENT_WIDTH
from ..solver.layout import FIELDS
from .sources import sources_digest
from .status import PoseStatus, Status

try:
    from . import _kernel as module
    problem = None
except ImportError as error:
    module, problem = None, f'it is not importable: {error}'

if module is not None and module.STATUS_FLAGS != {flag.name: flag.value for flag in Status}:
    module, problem = None, 'its status flags differ from pm_dynamics.kernels.status.Status (a stale build)'
elif module is not None and getattr(module, 'POSE_STATUS_FLAGS', None) != {flag.name: flag.value
                                                                          for flag in PoseStatus}:
    module, problem = None, 'its pose status flags differ from pm_dynamics.kernels.status.PoseStatus (a stale build)'
elif module is not None and tuple(module.MOTION_FIELDS) != FIELDS:
    module, problem = None, 'its motion row differs from pm_dynamics.solver.layout.FIELDS (a stale build)'
elif module is not None and getattr(module, 'SEGMENT_WIDTH', None) != SEGMENT_WIDTH:
    module, problem = None, 'its trajectory segment differs from pm_dynamics.motion.trajectory\'s (a stale build)'
elif module is not None and sources_digest() not in (None, module.SOURCES_DIGEST):
    module, problem = None, ('it was built from other C sources than those in pm_dynamics/kernels/src (a stale '
                             'build: reinstall, e.g. make, to rebuild it)')
