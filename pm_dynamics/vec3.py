"""3-vectors stored component-first: arrays of shape (3, ...) whose axis 0 holds x, y, z.

The solver's layout is (3, limbs, samples): components first so that x, y and z are contiguous slabs
and a dot or cross product is a handful of whole-array operations; samples last so that broadcasting a
platform vector (3, 1, N) or a limb constant (3, n, 1) keeps numpy's inner loop long. np.cross and
np.linalg.norm would gather strided data and cost microseconds each on tiny arrays.
Rotation matrices are (3, 3, N): R[i, j, sample].
"""

import numpy as np

_SMALL = 512   # below this many numbers one call (einsum, reduce) is cheapest; above, whole-slab products


def dot(a, b):
    """a . b over axis 0, broadcasting the other axes."""
    if a.size + b.size < _SMALL:
        return np.add.reduce(a * b, 0)
    return np.einsum('i...,i...->...', a, b)


_LEVI_CIVITA = np.zeros((3, 3, 3))
_LEVI_CIVITA[0, 1, 2] = _LEVI_CIVITA[1, 2, 0] = _LEVI_CIVITA[2, 0, 1] = 1.0
_LEVI_CIVITA[0, 2, 1] = _LEVI_CIVITA[2, 1, 0] = _LEVI_CIVITA[1, 0, 2] = -1.0


def cross(a, b):
    """a x b over axis 0, broadcasting the other axes."""
    if a.size + b.size < _SMALL:
        return np.einsum('ijk,j...,k...->i...', _LEVI_CIVITA, a, b)
    a0, a1, a2 = a
    b0, b1, b2 = b
    out = np.empty((3,) + np.broadcast(a0, b0).shape)
    c0, c1, c2 = out
    np.multiply(a1, b2, out=c0)
    c0 -= a2 * b1
    np.multiply(a2, b0, out=c1)
    c1 -= a0 * b2
    np.multiply(a0, b1, out=c2)
    c2 -= a1 * b0
    return out


def norm(a):
    """|a| over axis 0."""
    return np.sqrt(dot(a, a))


def rotate_constant(R, v):
    """R v for R (3, 3, N) and constant vectors v (3, M) -> (3, M, N)."""
    return R[:, 0, None, :] * v[0][:, None] + R[:, 1, None, :] * v[1][:, None] + R[:, 2, None, :] * v[2][:, None]


def rotate(R, v):
    """R v for R (3, 3, N) and one vector per sample v (3, N) -> (3, N)."""
    return np.einsum('ijN,jN->iN', R, v)


def rotate_back(R, v):
    """R^T v for R (3, 3, N) and v (3, N) -> (3, N)."""
    return np.einsum('jiN,jN->iN', R, v)


def matvec(M, v):
    """M v for matrices M (3, 3, ...) broadcast against vectors v (3, ...)."""
    return np.einsum('ij...,j...->i...', M, v)
