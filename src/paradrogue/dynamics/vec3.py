"""3-vector and 3 x 3 helpers of the compiled right-hand side and its load elements:
``out`` receives the result (no allocation); compiled-only (no Python wrappers). And
:func:`cross3`, the cross product of the Python-side statics."""

from __future__ import annotations

import numba as nb
import numpy as np

# The 3 x 3 helpers (about 54 call sites in rhs_kernel and its load elements) are inlined by
# LLVM, not by numba: forceinline marks them alwaysinline, so the machine code is that of an
# inlined helper (run time unchanged, trajectories bit-identical) while numba types and lowers
# each helper once, not once per call site (inline="always" inlines numba IR: rhs_kernel's
# first compilation about 11 -> 6 s, benchmarks/README.md "Cold start"). No reference
# counting, no wrappers: they are called from compiled code only. The load elements and flow
# fields are compiled with the same options.
helper3 = nb.njit(cache=True, no_cfunc_wrapper=True, no_cpython_wrapper=True, _nrt=False,
                  forceinline=True)


@helper3
def cross(a, b, out):
    x = a[1] * b[2] - a[2] * b[1]
    y = a[2] * b[0] - a[0] * b[2]
    z = a[0] * b[1] - a[1] * b[0]
    out[0], out[1], out[2] = x, y, z


@helper3
def skew(v, out):
    out[0, 0], out[0, 1], out[0, 2] = 0.0, -v[2], v[1]
    out[1, 0], out[1, 1], out[1, 2] = v[2], 0.0, -v[0]
    out[2, 0], out[2, 1], out[2, 2] = -v[1], v[0], 0.0


@helper3
def mm(a, b, out):
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]


@helper3
def mv(a, v, out):
    x = a[0, 0] * v[0] + a[0, 1] * v[1] + a[0, 2] * v[2]
    y = a[1, 0] * v[0] + a[1, 1] * v[1] + a[1, 2] * v[2]
    z = a[2, 0] * v[0] + a[2, 1] * v[1] + a[2, 2] * v[2]
    out[0], out[1], out[2] = x, y, z


@helper3
def mtv(a, v, out):
    x = a[0, 0] * v[0] + a[1, 0] * v[1] + a[2, 0] * v[2]
    y = a[0, 1] * v[0] + a[1, 1] * v[1] + a[2, 1] * v[2]
    z = a[0, 2] * v[0] + a[1, 2] * v[1] + a[2, 2] * v[2]
    out[0], out[1], out[2] = x, y, z


def cross3(a, b) -> np.ndarray:
    """``np.cross(a, b)`` of two 3-vectors, bit for bit (numpy's own operations: each
    component one product minus another, each rounded once), in scalar arithmetic: about
    1 us a call against numpy's 20 us (the Python Newton statics call it per residual)."""
    a0, a1, a2 = np.asarray(a, dtype=float).tolist()
    b0, b1, b2 = np.asarray(b, dtype=float).tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


__all__ = ["helper3", "cross", "skew", "mm", "mv", "mtv", "cross3"]
