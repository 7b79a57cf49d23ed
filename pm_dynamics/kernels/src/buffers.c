/* Arrays from Python through the buffer protocol (buffers.h). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "buffers.h"

/* The buffer's items are native-order `code` ('d' float64, 'i' int32). */
static int has_format(const Py_buffer *view, char code, Py_ssize_t itemsize)
{
    const char *format = view->format != NULL ? view->format : "B";
    if (view->itemsize != itemsize) return 0;
    if (format[0] == '@' || format[0] == '=') ++format;
#if PY_LITTLE_ENDIAN
    else if (format[0] == '<') ++format;
#endif
    return format[0] == code && format[1] == '\0';
}

int pm_acquire(PyObject *object, Py_buffer *view, const char *name, char code, int writable, Py_ssize_t items,
               Py_ssize_t other_items)
{
    const Py_ssize_t itemsize = code == 'd' ? 8 : 4;
    const char *type = code == 'd' ? "float64" : "int32";
    if (PyObject_GetBuffer(object, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0) {
        PyErr_Format(PyExc_TypeError, "%s must be a C-contiguous%s %s array, got %.100s", name,
                     writable ? " writable" : "", type, Py_TYPE(object)->tp_name);
        return -1;
    }
    const Py_ssize_t count = view->len / (view->itemsize > 0 ? view->itemsize : 1);
    if (!has_format(view, code, itemsize) || (items >= 0 && count != items && count != other_items)) {
        if (!has_format(view, code, itemsize))
            PyErr_Format(PyExc_TypeError, "%s must be a %s array, got format '%s'", name, type,
                         view->format != NULL ? view->format : "B");
        else
            PyErr_Format(PyExc_ValueError, "%s must hold %zd numbers%s, got %zd", name, items,
                         other_items >= 0 ? " (or 6: one load for every sample)" : "", count);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

int pm_add_type(PyObject *module, PyTypeObject *type, const char *name)
{
    if (PyType_Ready(type) < 0) return -1;
    Py_INCREF(type);
    if (PyModule_AddObject(module, name, (PyObject *)type) < 0) {
        Py_DECREF(type);
        return -1;
    }
    return 0;
}
