"""``dynamics.vec3.cross3``, the Python-side statics' cross product, is numpy's."""

from __future__ import annotations

import numpy as np

from paradrogue.dynamics.vec3 import cross3


def test_cross3_is_numpys_cross_bit_for_bit():
    """Verifies: 10,000 random pairs of 3-vectors over 16 decades, and lists and mixed
    signs of zero, give np.cross's bits; the result is a float (3,) array."""
    rng = np.random.default_rng(11)
    a = rng.normal(size=(10_000, 3)) * 10.0 ** rng.uniform(-8, 8, (10_000, 3))
    b = rng.normal(size=(10_000, 3)) * 10.0 ** rng.uniform(-8, 8, (10_000, 3))
    for ai, bi in zip(a, b, strict=True):
        assert np.array_equal(cross3(ai, bi), np.cross(ai, bi))
    for ai, bi in (([0.0, -0.0, 1.0], [1.0, 2.0, -0.0]), ([1, 2, 3], [4, 5, 6])):
        c = cross3(ai, bi)
        assert c.dtype == np.float64 and c.shape == (3,)
        assert np.array_equal(np.signbit(c), np.signbit(np.cross(np.asarray(ai, float),
                                                                  np.asarray(bi, float))))
        assert np.array_equal(c, np.cross(np.asarray(ai, float), np.asarray(bi, float)))
