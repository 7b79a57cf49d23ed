"""The compiled per-sample kernel: the inverse dynamics of `Manipulator.solve` in C, for one sample or a batch.

``available`` says whether the extension was built (at install time: pip install, make, colcon build); when
it is not, importing this package warns once and the numpy pipeline is the one to use. `CompiledKernel` is
its Python face; `Status` names the per-sample screen bits; pack.py documents the packed layout. `CompiledPose`
(with `PoseStatus`, pose_pack.py) is the same for pm_dynamics.pose: completion and forward kinematics.
`SamplePath` is a control tick's path through both, one sample at a time in buffers it owns.
"""

import warnings

from . import extension
from .compiled import CompiledKernel, KernelOutputs
from .pack import PackedMechanism, pack_model
from .pose import CompiledPose, PoseOutputs
from .pose_pack import pack_pose
from .sample_path import SampleProjector, SamplePath
from .status import PoseStatus, Status

available = extension.module is not None

if not available:
    warnings.warn(f'pm_dynamics: the compiled kernel is not available ({extension.problem}); the numpy pipeline '
                  'will be used. Reinstall the package with a C compiler (pip install, make, colcon build) to '
                  'build it.', RuntimeWarning, stacklevel=2)

__all__ = ['CompiledKernel', 'CompiledPose', 'KernelOutputs', 'PackedMechanism', 'PoseOutputs', 'PoseStatus',
           'SamplePath', 'SampleProjector', 'Status', 'available', 'pack_model', 'pack_pose']
