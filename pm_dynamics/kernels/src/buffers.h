/* Arrays from Python through the buffer protocol (no numpy C-API), shared by the kernel types. */
#ifndef PM_BUFFERS_H
#define PM_BUFFERS_H

#include <Python.h>

/* A batch of at least this many samples runs without the GIL, so that other Python threads (the node's tick)
 * run meanwhile. Fewer samples keep it: a thread that releases the GIL for a few microseconds may wait a
 * whole switch interval (5 ms) to take it back from a busy thread. */
#define RELEASE_GIL_SAMPLES 64

/* Acquires a C-contiguous buffer of `items` numbers of type `code` ('d' float64, 'i' int32; any number if `items`
 * < 0), or of `other_items` (if not negative); sets a TypeError or ValueError naming `name` and returns -1 else. */
int pm_acquire(PyObject *object, Py_buffer *view, const char *name, char code, int writable, Py_ssize_t items,
               Py_ssize_t other_items);

/* Readies `type` and adds it to the module as `name`; -1 on error. */
int pm_add_type(PyObject *module, PyTypeObject *type, const char *name);

#endif
