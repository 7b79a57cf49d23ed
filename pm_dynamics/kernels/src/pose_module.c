/* pm_dynamics.kernels._kernel.PoseKernel: the CPython face of the compiled pose solver (pose_*.c).
 *
 *   PoseKernel(reals, ints, pose_reals, pose_ints)   a packed mechanism (pack.py) and its pose constants
 *                                                      (pose_pack.py), copied and checked once
 *   PoseKernel.complete(independent, rates, accelerations, state, position, quaternion, twist, accel,
 *                       coordinates, out_rates, out_accelerations, status) -> int
 *   PoseKernel.forward(lengths, rates, accelerations, state, position, quaternion, twist, accel, coordinates,
 *                      branch, status) -> int
 *   PoseKernel.project(given_position, given_quaternion, given_twist, given_accel, state, position, quaternion,
 *                      twist, accel, coordinates, out_rates, out_accelerations, distance, status) -> int
 *
 * All three solve N samples (N = len(status)) one after the other, each continued from the previous one solved (the
 * first from `state`, which ends as the last solved sample's: where the next call continues), and return how
 * many have a status (PoseStatus bits; a flagged sample's outputs are zero). Every array is C-contiguous float64
 * (status, branch: int32): inputs (N, n) (project's: (N, 3), (N, 4), (N, 6), (N, 6)), state (POSE_STATE_WIDTH,),
 * position (N, 3), quaternion (N, 4), distance (N, 2), the others (N, 6). forward's rates and twist, accelerations and accel are None together when not wanted.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <string.h>

#include "buffers.h"
#include "pm_pose.h"
#include "tables.h"

typedef struct {
    PyObject_HEAD
    pm_pose_solver solver;
    int ready;   /* set once by __init__ */
} PoseKernelObject;

static int copy_pack(PyObject *object, const char *name, char code, void *target, size_t bytes)
{
    Py_buffer view;
    if (pm_acquire(object, &view, name, code, 0, (Py_ssize_t)(bytes / (code == 'd' ? 8 : 4)), -1) < 0) return -1;
    memcpy(target, view.buf, bytes);
    PyBuffer_Release(&view);
    return 0;
}

static int PoseKernel_init(PoseKernelObject *self, PyObject *args, PyObject *kwargs)
{
    static char *keywords[] = {"reals", "ints", "pose_reals", "pose_ints", NULL};
    PyObject *arrays[4];
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "OOOO:PoseKernel", keywords, &arrays[0], &arrays[1], &arrays[2],
                                     &arrays[3]))
        return -1;
    if (self->ready) {
        PyErr_SetString(PyExc_TypeError, "a PoseKernel is built once: make a new one for another mechanism");
        return -1;
    }
    pm_pose_solver *s = &self->solver;
    if (copy_pack(arrays[0], "reals", 'd', &s->m.r, sizeof(s->m.r)) < 0
        || copy_pack(arrays[1], "ints", 'i', &s->m.i, sizeof(s->m.i)) < 0
        || copy_pack(arrays[2], "pose_reals", 'd', &s->r, sizeof(s->r)) < 0
        || copy_pack(arrays[3], "pose_ints", 'i', &s->i, sizeof(s->i)) < 0)
        return -1;
    const char *problem = pm_mechanism_problem(&s->m);
    if (problem != NULL) {
        PyErr_Format(PyExc_ValueError, "invalid packed mechanism: %s", problem);
        return -1;
    }
    problem = pm_pose_problem(s);
    if (problem != NULL) {
        PyErr_Format(PyExc_ValueError, "invalid pose constants: %s", problem);
        return -1;
    }
    self->ready = 1;
    return 0;
}

enum { KNOWN, RATES, ACCELERATIONS, STATE, POSITION, QUATERNION, TWIST, ACCEL, COORDINATES, EXTRA };
enum { OUT_RATES = EXTRA, OUT_ACCELERATIONS, COMPLETE_STATUS, COMPLETE_BUFFERS };
enum { BRANCH = EXTRA, FORWARD_STATUS, FORWARD_BUFFERS };
enum { PER_LIMB = -1, WHOLE_STATE = -2 };

typedef struct {
    const char *name;
    char code;       /* 'd' float64, 'i' int32 */
    char writable;
    int width;       /* numbers per sample, PER_LIMB (n), or WHOLE_STATE (POSE_STATE_WIDTH in all) */
    char optional;   /* None allowed */
} buffer_spec;

static const buffer_spec COMPLETE_SPECS[COMPLETE_BUFFERS] = {
    {"independent", 'd', 0, PER_LIMB, 0}, {"rates", 'd', 0, PER_LIMB, 0}, {"accelerations", 'd', 0, PER_LIMB, 0},
    {"state", 'd', 1, WHOLE_STATE, 0}, {"position", 'd', 1, 3, 0}, {"quaternion", 'd', 1, 4, 0},
    {"twist", 'd', 1, 6, 0}, {"accel", 'd', 1, 6, 0}, {"coordinates", 'd', 1, 6, 0}, {"out_rates", 'd', 1, 6, 0},
    {"out_accelerations", 'd', 1, 6, 0}, {"status", 'i', 1, 1, 0},
};

static const buffer_spec FORWARD_SPECS[FORWARD_BUFFERS] = {
    {"lengths", 'd', 0, PER_LIMB, 0}, {"rates", 'd', 0, PER_LIMB, 1}, {"accelerations", 'd', 0, PER_LIMB, 1},
    {"state", 'd', 1, WHOLE_STATE, 0}, {"position", 'd', 1, 3, 0}, {"quaternion", 'd', 1, 4, 0},
    {"twist", 'd', 1, 6, 1}, {"accel", 'd', 1, 6, 1}, {"coordinates", 'd', 1, 6, 0}, {"branch", 'i', 1, 1, 0},
    {"status", 'i', 1, 1, 0},
};

enum { GIVEN_POSITION, GIVEN_QUATERNION, GIVEN_TWIST, GIVEN_ACCEL, PROJECT_STATE, PROJECT_POSITION,
       PROJECT_QUATERNION, PROJECT_TWIST, PROJECT_ACCEL, PROJECT_COORDINATES, PROJECT_RATES, PROJECT_ACCELERATIONS,
       DISTANCE, PROJECT_STATUS, PROJECT_BUFFERS };

static const buffer_spec PROJECT_SPECS[PROJECT_BUFFERS] = {
    {"given_position", 'd', 0, 3, 0}, {"given_quaternion", 'd', 0, 4, 0}, {"given_twist", 'd', 0, 6, 0},
    {"given_accel", 'd', 0, 6, 0}, {"state", 'd', 1, WHOLE_STATE, 0}, {"position", 'd', 1, 3, 0},
    {"quaternion", 'd', 1, 4, 0}, {"twist", 'd', 1, 6, 0}, {"accel", 'd', 1, 6, 0}, {"coordinates", 'd', 1, 6, 0},
    {"out_rates", 'd', 1, 6, 0}, {"out_accelerations", 'd', 1, 6, 0}, {"distance", 'd', 1, 2, 0},
    {"status", 'i', 1, 1, 0},
};

static void release(Py_buffer views[], const int held[], int count)
{
    for (int b = 0; b < count; ++b)
        if (held[b]) PyBuffer_Release(&views[b]);
}

/* Acquires every buffer of `specs` (the last: status, whose length is N); returns N, or -1 with the buffers
 * released and an exception set. */
static Py_ssize_t acquire_all(PyObject *const *args, Py_ssize_t nargs, const buffer_spec specs[], int count, int n,
                              Py_buffer views[], int held[])
{
    memset(held, 0, count * sizeof(int));
    if (nargs != count) {
        PyErr_Format(PyExc_TypeError, "takes %d arguments (%zd given)", count, nargs);
        return -1;
    }
    if (pm_acquire(args[count - 1], &views[count - 1], "status", 'i', 1, -1, -1) < 0) return -1;
    held[count - 1] = 1;
    const Py_ssize_t samples = views[count - 1].len / (Py_ssize_t)sizeof(int32_t);
    for (int b = 0; b < count - 1; ++b) {
        const buffer_spec *spec = &specs[b];
        if (args[b] == Py_None) {
            if (spec->optional) continue;
            PyErr_Format(PyExc_TypeError, "%s must not be None", spec->name);
        } else {
            const Py_ssize_t items = spec->width == WHOLE_STATE ? PM_POSE_STATE_WIDTH
                                     : (spec->width == PER_LIMB ? n : spec->width) * samples;
            if (pm_acquire(args[b], &views[b], spec->name, spec->code, spec->writable, items, -1) == 0) {
                held[b] = 1;
                continue;
            }
        }
        release(views, held, count);
        return -1;
    }
    return samples;
}

static double *row(Py_buffer views[], const int held[], int b, int width, Py_ssize_t sample)
{
    return held[b] ? (double *)views[b].buf + width * sample : NULL;
}

/* Zeroes a flagged sample's outputs. */
static void zero_output(pm_pose_output *out)
{
    double *fields[7] = {out->position, out->quaternion, out->twist, out->accel, out->coordinates, out->rates,
                         out->accelerations};
    const int widths[7] = {3, 4, 6, 6, 6, 6, 6};
    for (int f = 0; f < 7; ++f)
        if (fields[f] != NULL) memset(fields[f], 0, widths[f] * sizeof(double));
    if (out->branch != NULL) *out->branch = 0;
}

/* Every sample in order, each continued from the state the previous one left; returns how many were flagged. */
static Py_ssize_t solve_samples(const pm_pose_solver *s, int forward, Py_buffer views[], const int held[],
                                Py_ssize_t samples)
{
    const int n = s->m.i.limb_count;
    int32_t *status = views[forward ? FORWARD_STATUS : COMPLETE_STATUS].buf;
    double *state = views[STATE].buf;
    Py_ssize_t bad = 0;
    for (Py_ssize_t k = 0; k < samples; ++k) {
        const double *known = row(views, held, KNOWN, n, k), *rates = row(views, held, RATES, n, k);
        const double *accelerations = row(views, held, ACCELERATIONS, n, k);
        pm_pose_output out = {row(views, held, POSITION, 3, k), row(views, held, QUATERNION, 4, k),
                              row(views, held, TWIST, 6, k), row(views, held, ACCEL, 6, k),
                              row(views, held, COORDINATES, 6, k), NULL, NULL, NULL};
        if (forward) {
            out.branch = (int32_t *)views[BRANCH].buf + k;
            status[k] = pm_forward_sample(s, known, rates, accelerations, state, &out);
        } else {
            out.rates = row(views, held, OUT_RATES, 6, k);
            out.accelerations = row(views, held, OUT_ACCELERATIONS, 6, k);
            status[k] = pm_complete_sample(s, known, rates, accelerations, state, &out);
        }
        if (status[k] != 0) zero_output(&out);
        bad += status[k] != 0;
    }
    return bad;
}

/* project's samples in order, likewise; a flagged sample's distance is zero too. */
static Py_ssize_t project_samples(const pm_pose_solver *s, Py_buffer views[], const int held[], Py_ssize_t samples)
{
    int32_t *status = views[PROJECT_STATUS].buf;
    double *state = views[PROJECT_STATE].buf;
    Py_ssize_t bad = 0;
    for (Py_ssize_t k = 0; k < samples; ++k) {
        pm_pose_output out = {row(views, held, PROJECT_POSITION, 3, k), row(views, held, PROJECT_QUATERNION, 4, k),
                              row(views, held, PROJECT_TWIST, 6, k), row(views, held, PROJECT_ACCEL, 6, k),
                              row(views, held, PROJECT_COORDINATES, 6, k), row(views, held, PROJECT_RATES, 6, k),
                              row(views, held, PROJECT_ACCELERATIONS, 6, k), NULL};
        double *distance = row(views, held, DISTANCE, 2, k);
        status[k] = pm_project_sample(s, row(views, held, GIVEN_POSITION, 3, k),
                                      row(views, held, GIVEN_QUATERNION, 4, k), row(views, held, GIVEN_TWIST, 6, k),
                                      row(views, held, GIVEN_ACCEL, 6, k), state, &out, distance);
        if (status[k] != 0) {
            zero_output(&out);
            distance[0] = distance[1] = 0.0;
        }
        bad += status[k] != 0;
    }
    return bad;
}

static PyObject *PoseKernel_project(PoseKernelObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    Py_buffer views[PROJECT_BUFFERS];
    int held[PROJECT_BUFFERS];
    if (!self->ready) {
        PyErr_SetString(PyExc_TypeError, "PoseKernel.__init__ has not run");
        return NULL;
    }
    if (self->solver.i.coordinate_count == 0) {
        PyErr_SetString(PyExc_ValueError, "project: the mechanism has no independent coordinates");
        return NULL;
    }
    const Py_ssize_t samples = acquire_all(args, nargs, PROJECT_SPECS, PROJECT_BUFFERS, self->solver.m.i.limb_count,
                                           views, held);
    if (samples < 0) return NULL;
    Py_ssize_t bad;
    if (samples >= RELEASE_GIL_SAMPLES) {
        Py_BEGIN_ALLOW_THREADS
        bad = project_samples(&self->solver, views, held, samples);
        Py_END_ALLOW_THREADS
    } else {
        bad = project_samples(&self->solver, views, held, samples);
    }
    release(views, held, PROJECT_BUFFERS);
    return PyLong_FromSsize_t(bad);
}

static PyObject *run(PoseKernelObject *self, int forward, PyObject *const *args, Py_ssize_t nargs)
{
    const buffer_spec *specs = forward ? FORWARD_SPECS : COMPLETE_SPECS;
    const int count = forward ? FORWARD_BUFFERS : COMPLETE_BUFFERS;
    Py_buffer views[COMPLETE_BUFFERS];
    int held[COMPLETE_BUFFERS];
    if (!self->ready) {
        PyErr_SetString(PyExc_TypeError, "PoseKernel.__init__ has not run");
        return NULL;
    }
    if (!forward && self->solver.i.coordinate_count == 0) {
        PyErr_SetString(PyExc_ValueError, "complete: the mechanism has no independent coordinates");
        return NULL;
    }
    const Py_ssize_t samples = acquire_all(args, nargs, specs, count, self->solver.m.i.limb_count, views, held);
    if (samples < 0) return NULL;
    if (forward && (held[RATES] != held[TWIST] || held[ACCELERATIONS] != held[ACCEL]
                    || (held[ACCELERATIONS] && !held[RATES]))) {
        release(views, held, count);
        PyErr_SetString(PyExc_ValueError, "forward: rates and twist, accelerations and accel come together, and "
                                          "accelerations need rates");
        return NULL;
    }
    Py_ssize_t bad;
    if (samples >= RELEASE_GIL_SAMPLES) {
        Py_BEGIN_ALLOW_THREADS
        bad = solve_samples(&self->solver, forward, views, held, samples);
        Py_END_ALLOW_THREADS
    } else {
        bad = solve_samples(&self->solver, forward, views, held, samples);
    }
    release(views, held, count);
    return PyLong_FromSsize_t(bad);
}

static PyObject *PoseKernel_complete(PoseKernelObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    return run(self, 0, args, nargs);
}

static PyObject *PoseKernel_forward(PoseKernelObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    return run(self, 1, args, nargs);
}

static PyMethodDef PoseKernel_methods[] = {
    {"complete", (PyCFunction)(void (*)(void))PoseKernel_complete, METH_FASTCALL,
     "complete(independent, rates, accelerations, state, position, quaternion, twist, accel, coordinates, "
     "out_rates, out_accelerations, status) -> number of samples with a status"},
    {"forward", (PyCFunction)(void (*)(void))PoseKernel_forward, METH_FASTCALL,
     "forward(lengths, rates, accelerations, state, position, quaternion, twist, accel, coordinates, branch, "
     "status) -> number of samples with a status"},
    {"project", (PyCFunction)(void (*)(void))PoseKernel_project, METH_FASTCALL,
     "project(given_position, given_quaternion, given_twist, given_accel, state, position, quaternion, twist, accel, "
     "coordinates, out_rates, out_accelerations, distance, status) -> number of samples with a status"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject PoseKernelType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "pm_dynamics.kernels._kernel.PoseKernel",
    .tp_basicsize = sizeof(PoseKernelObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "PoseKernel(reals, ints, pose_reals, pose_ints): the compiled completion and forward kinematics of "
              "one packed mechanism",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)PoseKernel_init,
    .tp_methods = PoseKernel_methods,
};

int pm_add_pose_kernel(PyObject *module)
{
    if (pm_add_type(module, &PoseKernelType, "PoseKernel") < 0) return -1;
    return PyModule_AddIntConstant(module, "POSE_STATE_WIDTH", PM_POSE_STATE_WIDTH);
}
