"""The flight-envelope table says when a point's bound did not converge."""

from __future__ import annotations

from paradrogue.report.system_sections import _bound_cell


def test_bound_cell_marks_a_bound_that_did_not_converge():
    """Verifies: a converged bound is its RMS / max; one that did not converge says so (its
    numbers are the last iterate's, an upper estimate); a failed one says failed."""
    b = {"rms_error_after_5s_m": 0.0123, "max_error_after_5s_m": 0.0456}
    assert _bound_cell({**b, "converged": True}) == "0.012 / 0.046"
    assert _bound_cell({**b, "converged": False}) == "0.012 / 0.046 (not converged)"
    assert _bound_cell({"error": "StaticsError: x"}) == "failed"
