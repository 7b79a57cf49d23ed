/* pm_dynamics.kernels._kernel: the CPython face of the compiled kernel (no numpy C-API: arrays are read and
 * written through the buffer protocol).
 *
 *   Kernel(reals, ints)   a packed mechanism (pack.py), copied and checked once
 *   Kernel.solve(motion, improved, lengths, velocities, accelerations, forces, limb_omega, limb_epsilon,
 *                status) -> int
 *       fills the outputs of N samples (N = len(status)) and returns how many samples have a status; every
 *       array is C-contiguous: motion float64 (N, 25), the rows of solver.layout.MotionBatch (MOTION_FIELDS);
 *       outputs float64 (N, n) x 4, (N, n, 3) x 2 and status int32 (N,).
 *   PoseKernel            the compiled pose solver (pose_module.c)
 *   TrajectorySampler     one time of a trajectory's segment (trajectory_sample.c)
 *   layout()              {'reals': ((name, offset, count), ...), 'ints': (...), 'pose_reals': ..., ...}: the packs'
 *                         fields (tables.c)
 *   STATUS_FLAGS, POSE_STATUS_FLAGS   {name: bit value} (tables.c); MOTION_FIELDS ((name, width), ...) in column
 *                         order; POSE_STATE_FIELDS likewise; MAX_LIMBS, MAX_JOINTS, MAX_NORMALS; RELEASE_GIL_SAMPLES
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <string.h>

#include "buffers.h"
#include "pm_kernel.h"

#ifndef PM_SOURCES_DIGEST
#define PM_SOURCES_DIGEST ""   /* setup.py defines it: the sha256 of the C sources (kernels/sources.py) */
#endif
#include "tables.h"

typedef struct {
    PyObject_HEAD
    pm_mechanism mechanism;
    int ready;   /* set once by __init__: the mechanism never changes under a running batch */
} KernelObject;

static int Kernel_init(KernelObject *self, PyObject *args, PyObject *kwargs)
{
    static char *keywords[] = {"reals", "ints", NULL};
    PyObject *reals, *ints;
    Py_buffer views[2];
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "OO:Kernel", keywords, &reals, &ints)) return -1;
    if (self->ready) {
        PyErr_SetString(PyExc_TypeError, "a Kernel is built once: make a new one for another mechanism");
        return -1;
    }
    if (pm_acquire(reals, &views[0], "reals", 'd', 0, sizeof(pm_reals) / sizeof(double), -1) < 0) return -1;
    if (pm_acquire(ints, &views[1], "ints", 'i', 0, sizeof(pm_ints) / sizeof(int32_t), -1) < 0) {
        PyBuffer_Release(&views[0]);
        return -1;
    }
    memcpy(&self->mechanism.r, views[0].buf, sizeof(pm_reals));
    memcpy(&self->mechanism.i, views[1].buf, sizeof(pm_ints));
    PyBuffer_Release(&views[0]);
    PyBuffer_Release(&views[1]);
    const char *problem = pm_mechanism_problem(&self->mechanism);
    if (problem != NULL) {
        PyErr_Format(PyExc_ValueError, "invalid packed mechanism: %s", problem);
        return -1;
    }
    self->ready = 1;
    return 0;
}

enum { MOTION, LENGTHS, VELOCITIES, ACCELERATIONS, FORCES, LIMB_OMEGA, LIMB_EPSILON, STATUS, BUFFERS };

/* Column offsets of the motion row's fields (PM_MOTION_FIELDS). */
#define PM_MOTION_OFFSET_ITEM(name, width) MOTION_##name, MOTION_##name##_END = MOTION_##name + (width) - 1,
enum { PM_MOTION_FIELDS(PM_MOTION_OFFSET_ITEM) };
#undef PM_MOTION_OFFSET_ITEM

/* Solves every sample; returns how many have a status. */
static Py_ssize_t solve_samples(const pm_mechanism *m, Py_buffer *views, int improved, Py_ssize_t samples)
{
    const int n = m->i.limb_count;
    const double *motion = views[MOTION].buf;
    int32_t *status = views[STATUS].buf;
    Py_ssize_t bad = 0;
    for (Py_ssize_t s = 0; s < samples; ++s) {
        const double *row = motion + PM_MOTION_WIDTH * s;
        const pm_sample_input in = {row + MOTION_position, row + MOTION_quaternion, row + MOTION_twist,
                                    row + MOTION_accel, row + MOTION_wrench};
        pm_sample_output out = {(double *)views[LENGTHS].buf + n * s, (double *)views[VELOCITIES].buf + n * s,
                                (double *)views[ACCELERATIONS].buf + n * s, (double *)views[FORCES].buf + n * s,
                                (double *)views[LIMB_OMEGA].buf + 3 * n * s,
                                (double *)views[LIMB_EPSILON].buf + 3 * n * s};
        status[s] = pm_solve_sample(m, &in, improved, &out);
        bad += status[s] != 0;
    }
    return bad;
}

static PyObject *Kernel_solve(KernelObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    static const char *names[BUFFERS] = {"motion", "lengths", "velocities", "accelerations", "forces",
                                         "limb_omega", "limb_epsilon", "status"};
    static const int per_sample[BUFFERS] = {PM_MOTION_WIDTH, 1, 1, 1, 1, 3, 3, 1};   /* per limb from LENGTHS on */
    if (nargs != BUFFERS + 1) {
        PyErr_Format(PyExc_TypeError, "solve() takes %d arguments (%zd given)", BUFFERS + 1, nargs);
        return NULL;
    }
    if (!self->ready) {
        PyErr_SetString(PyExc_TypeError, "Kernel.__init__ has not run");
        return NULL;
    }
    PyObject *arrays[BUFFERS];
    for (int b = 0; b < BUFFERS; ++b) arrays[b] = args[b < LENGTHS ? b : b + 1];   /* args[1]: improved */
    const int improved = PyObject_IsTrue(args[1]);
    if (improved < 0) return NULL;
    const Py_ssize_t n = self->mechanism.i.limb_count;

    Py_buffer views[BUFFERS];
    int held[BUFFERS] = {0};
    if (pm_acquire(arrays[STATUS], &views[STATUS], names[STATUS], 'i', 1, -1, -1) < 0) return NULL;
    held[STATUS] = 1;
    const Py_ssize_t samples = views[STATUS].len / (Py_ssize_t)sizeof(int32_t);
    int ok = 1;
    for (int b = 0; ok && b < STATUS; ++b) {
        const Py_ssize_t items = per_sample[b] * (b >= LENGTHS ? n : 1) * samples;
        ok = pm_acquire(arrays[b], &views[b], names[b], 'd', b >= LENGTHS, items, -1) == 0;
        held[b] = ok;
    }
    if (!ok && PyErr_ExceptionMatches(PyExc_ValueError)) {   /* say where the expected count comes from */
        PyObject *type, *value, *traceback;
        PyErr_Fetch(&type, &value, &traceback);
        PyErr_Format(PyExc_ValueError, "%S (%zd samples: the length of status; %zd limbs)", value, samples, n);
        Py_XDECREF(type);
        Py_XDECREF(value);
        Py_XDECREF(traceback);
    }
    Py_ssize_t bad = 0;
    if (ok) {
        if (samples >= RELEASE_GIL_SAMPLES) {
            Py_BEGIN_ALLOW_THREADS
            bad = solve_samples(&self->mechanism, views, improved, samples);
            Py_END_ALLOW_THREADS
        } else {
            bad = solve_samples(&self->mechanism, views, improved, samples);
        }
    }
    for (int b = 0; b < BUFFERS; ++b)
        if (held[b]) PyBuffer_Release(&views[b]);
    return ok ? PyLong_FromSsize_t(bad) : NULL;
}

static PyObject *Kernel_limb_count(KernelObject *self, void *closure)
{
    (void)closure;
    return PyLong_FromLong(self->mechanism.i.limb_count);
}

static PyMethodDef Kernel_methods[] = {
    {"solve", (PyCFunction)(void (*)(void))Kernel_solve, METH_FASTCALL,
     "solve(motion, improved, lengths, velocities, accelerations, forces, limb_omega, limb_epsilon, status) -> "
     "number of samples with a status"},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef Kernel_getset[] = {
    {"limb_count", (getter)Kernel_limb_count, NULL, "n, the number of actuated limbs", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyTypeObject KernelType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "pm_dynamics.kernels._kernel.Kernel",
    .tp_basicsize = sizeof(KernelObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Kernel(reals, ints): the compiled inverse dynamics of one packed mechanism",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Kernel_init,
    .tp_methods = Kernel_methods,
    .tp_getset = Kernel_getset,
};

static PyMethodDef module_methods[] = {
    {"layout", pm_layout, METH_NOARGS,
     "layout() -> {'reals': ((name, offset, count), ...), 'ints': (...), 'pose_reals': (...), 'pose_ints': (...), "
     "'reals_size': int, 'ints_size': int, 'pose_reals_size': int, 'pose_ints_size': int}"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module_definition = {
    PyModuleDef_HEAD_INIT, "_kernel", "The compiled per-sample inverse dynamics of pm_dynamics.", -1,
    module_methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__kernel(void)
{
    PyObject *module = PyModule_Create(&module_definition);
    if (module == NULL) return NULL;
    if (pm_add_type(module, &KernelType, "Kernel") < 0 || pm_add_status_flags(module) < 0
        || pm_add_motion_fields(module) < 0 || pm_add_pose_state_fields(module) < 0
        || PyModule_AddStringConstant(module, "SOURCES_DIGEST", PM_SOURCES_DIGEST) < 0
        || pm_add_pose_kernel(module) < 0 || pm_add_trajectory_sampler(module) < 0
        || PyModule_AddIntConstant(module, "MAX_LIMBS", PM_MAX_LIMBS) < 0
        || PyModule_AddIntConstant(module, "MAX_JOINTS", PM_MAX_JOINTS) < 0
        || PyModule_AddIntConstant(module, "MAX_NORMALS", PM_MAX_NORMALS) < 0
        || PyModule_AddIntConstant(module, "RELEASE_GIL_SAMPLES", RELEASE_GIL_SAMPLES) < 0)
        goto fail;
    return module;
fail:
    Py_DECREF(module);
    return NULL;
}
