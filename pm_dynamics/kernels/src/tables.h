/* Tables exported to Python (tables.c). */
#ifndef PM_TABLES_H
#define PM_TABLES_H

#include <Python.h>

/* layout() -> {'reals': ((name, offset, count), ...), 'ints': (...), 'pose_reals': (...), 'pose_ints': (...),
 *             'reals_size': n, 'ints_size': n, 'pose_reals_size': n, 'pose_ints_size': n} */
PyObject *pm_layout(PyObject *module, PyObject *unused);

/* Adds STATUS_FLAGS and POSE_STATUS_FLAGS = {name: bit value} to the module; -1 on error. */
int pm_add_status_flags(PyObject *module);

/* Adds MOTION_FIELDS = ((name, width), ...), the columns of a motion row, to the module; -1 on error. */
int pm_add_motion_fields(PyObject *module);

/* Adds POSE_STATE_FIELDS = ((name, width), ...), the fields of a pose state, to the module; -1 on error. */
int pm_add_pose_state_fields(PyObject *module);

/* Adds the PoseKernel type and POSE_STATE_WIDTH to the module (pose_module.c); -1 on error. */
int pm_add_pose_kernel(PyObject *module);

/* Adds the TrajectorySampler type and SEGMENT_WIDTH to the module (trajectory_sample.c); -1 on error. */
int pm_add_trajectory_sampler(PyObject *module);

#endif
