/* pm_dynamics.kernels._kernel.TrajectorySampler: one time of a Trajectory's segment, in C (what a control tick
 * samples). The formulas and the order of every sum are those of motion/trajectory_scalar.py (SampleCursor._moving,
 * angular_rates_of_one, orientation_of_one), which states them; the results equal its to the last bit but for
 * sin and cos, which both take from the C library.
 *
 *   TrajectorySampler(series, small_angle)   so3's Taylor coefficients of a, b, a'/theta, b'/theta in x = theta^2
 *                                            (4 x 6, highest power last) and the angle below which they are used
 *   TrajectorySampler.sample(segment, t, position, quaternion, twist, accel) -> None
 *       segment: float64 (SEGMENT_WIDTH,) = the 6 coordinates' polynomial coefficients c_0 .. c_5 (coordinate by
 *       coordinate; lower degrees padded with zeros), the segment's first quaternion q0 (xyzw), its start t0 and
 *       duration T (s); t (s) in it. Writes position (3,), quaternion (4,), twist (6,), accel (6,), float64.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <math.h>
#include <string.h>

#include "buffers.h"
#include "tables.h"

#define COEFFICIENTS 36
#define SEGMENT_WIDTH (COEFFICIENTS + 6)   /* c (6 x 6), q0 (4), t0, T */

typedef struct {
    PyObject_HEAD
    double series[4][6];   /* rows a, b, a'/theta, b'/theta; columns x^0 .. x^5 */
    double small_angle;
    int ready;
} SamplerObject;

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* omega = J(phi) phi', epsilon = J(phi) phi'' + J'(phi, phi') phi' (trajectory_scalar.angular_rates_of_one). */
static void angular_rates(const SamplerObject *self, const double phi[3], const double dphi[3],
                          const double ddphi[3], double omega[3], double epsilon[3])
{
    const double theta = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
    double k[4];   /* a, b, a'/theta, b'/theta */
    if (theta < self->small_angle) {
        const double x = theta * theta;
        for (int r = 0; r < 4; ++r) {
            const double *c = self->series[r];
            k[r] = ((((c[5] * x + c[4]) * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
        }
    } else {
        const double s = sin(theta), c = cos(theta);
        const double t2 = theta * theta, t3 = theta * theta * theta;
        k[0] = (1.0 - c) / t2;
        k[1] = (theta - s) / t3;
        k[2] = s / t3 - 2.0 * (1.0 - c) / (t2 * t2);
        k[3] = (1.0 - c) / (t2 * t2) - 3.0 * (theta - s) / (t2 * t3);
    }
    const double a = k[0], b = k[1];
    const double rate = phi[0] * dphi[0] + phi[1] * dphi[1] + phi[2] * dphi[2];
    double c1[3], c2[3], d1[3], d2[3], d3[3];
    cross(phi, dphi, c1);
    cross(phi, ddphi, d1);
    cross(phi, c1, c2);
    cross(phi, d1, d2);
    cross(dphi, c1, d3);
    const double da = k[2] * rate, db = k[3] * rate;
    for (int j = 0; j < 3; ++j) {
        omega[j] = dphi[j] + a * c1[j] + b * c2[j];
        epsilon[j] = ddphi[j] + a * d1[j] + b * d2[j] + da * c1[j] + db * c2[j] + b * d3[j];
    }
}

/* exp([phi]x) R(q0) as a quaternion xyzw (trajectory_scalar.orientation_of_one). */
static void orientation(const double phi[3], const double q0[4], double q[4])
{
    const double pi = 3.141592653589793;   /* math.pi */
    const double theta = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
    const double x = pi * (theta / (2.0 * pi));
    const double scale = 0.5 * (x != 0.0 ? sin(x) / x : 1.0);
    const double pv[3] = {scale * phi[0], scale * phi[1], scale * phi[2]}, pw = cos(0.5 * theta);
    double c[3];
    cross(pv, q0, c);
    for (int j = 0; j < 3; ++j) q[j] = pw * q0[j] + q0[3] * pv[j] + c[j];
    q[3] = pw * q0[3] - (pv[0] * q0[0] + pv[1] * q0[1] + pv[2] * q0[2]);
}

/* The sample at t of one segment (SampleCursor._moving). */
static void sample_segment(const SamplerObject *self, const double *segment, double t, double position[3],
                           double quaternion[4], double twist[6], double accel[6])
{
    const double *q0 = segment + COEFFICIENTS, t0 = segment[COEFFICIENTS + 4], T = segment[COEFFICIENTS + 5];
    const double T2 = T * T;
    double s = (t - t0) / T;
    if (s > 1.0) s = 1.0;   /* min(s, 1.0) */
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    const double w1 = 1.0 / T, w2 = 2.0 * s / T, w3 = 3.0 * s2 / T, w4 = 4.0 * s3 / T, w5 = 5.0 * s4 / T;
    const double v2 = 2.0 / T2, v3 = 6.0 * s / T2, v4 = 12.0 * s2 / T2, v5 = 20.0 * s3 / T2;
    double y[6], dy[6], ddy[6];
    for (int i = 0; i < 6; ++i) {
        const double *c = segment + 6 * i;
        y[i] = c[0] + s * c[1] + s2 * c[2] + s3 * c[3] + s4 * c[4] + s5 * c[5];
        dy[i] = w1 * c[1] + w2 * c[2] + w3 * c[3] + w4 * c[4] + w5 * c[5];
        ddy[i] = v2 * c[2] + v3 * c[3] + v4 * c[4] + v5 * c[5];
    }
    memcpy(position, y, 3 * sizeof(double));
    memcpy(twist, dy, 3 * sizeof(double));
    memcpy(accel, ddy, 3 * sizeof(double));
    angular_rates(self, y + 3, dy + 3, ddy + 3, twist + 3, accel + 3);
    orientation(y + 3, q0, quaternion);
}

static int Sampler_init(SamplerObject *self, PyObject *args, PyObject *kwargs)
{
    static char *keywords[] = {"series", "small_angle", NULL};
    PyObject *series;
    double small_angle;
    Py_buffer view;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "Od:TrajectorySampler", keywords, &series, &small_angle))
        return -1;
    if (pm_acquire(series, &view, "series", 'd', 0, 24, -1) < 0) return -1;
    memcpy(self->series, view.buf, sizeof(self->series));
    PyBuffer_Release(&view);
    self->small_angle = small_angle;
    self->ready = 1;
    return 0;
}

static PyObject *Sampler_sample(SamplerObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    static const char *names[] = {"segment", "position", "quaternion", "twist", "accel"};
    static const Py_ssize_t sizes[] = {SEGMENT_WIDTH, 3, 4, 6, 6};
    if (nargs != 6) {
        PyErr_Format(PyExc_TypeError, "sample() takes 6 arguments (%zd given)", nargs);
        return NULL;
    }
    if (!self->ready) {
        PyErr_SetString(PyExc_TypeError, "TrajectorySampler.__init__ has not run");
        return NULL;
    }
    const double t = PyFloat_AsDouble(args[1]);
    if (t == -1.0 && PyErr_Occurred()) return NULL;
    Py_buffer views[5];
    int held = 0;
    for (; held < 5; ++held) {
        PyObject *array = args[held == 0 ? 0 : held + 1];
        if (pm_acquire(array, &views[held], names[held], 'd', held > 0, sizes[held], -1) < 0) break;
    }
    if (held == 5)
        sample_segment(self, views[0].buf, t, views[1].buf, views[2].buf, views[3].buf, views[4].buf);
    for (int b = 0; b < held; ++b) PyBuffer_Release(&views[b]);
    if (held < 5) return NULL;
    Py_RETURN_NONE;
}

static PyMethodDef Sampler_methods[] = {
    {"sample", (PyCFunction)(void (*)(void))Sampler_sample, METH_FASTCALL,
     "sample(segment, t, position, quaternion, twist, accel) -> None: the segment's sample at t, written into the "
     "four arrays"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject SamplerType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "pm_dynamics.kernels._kernel.TrajectorySampler",
    .tp_basicsize = sizeof(SamplerObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "TrajectorySampler(series, small_angle): one time of a trajectory's segment (trajectory_scalar.py)",
    .tp_methods = Sampler_methods,
    .tp_init = (initproc)Sampler_init,
    .tp_new = PyType_GenericNew,
};

int pm_add_trajectory_sampler(PyObject *module)
{
    if (pm_add_type(module, &SamplerType, "TrajectorySampler") < 0) return -1;
    return PyModule_AddIntConstant(module, "SEGMENT_WIDTH", SEGMENT_WIDTH);
}
