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


def test_cli_text_marks_a_bound_that_did_not_converge(monkeypatch):
    """Verifies: ``paradrogue flight-envelope`` prints a point's bound with
    ``(not converged)`` where its optimiser did not converge, and plainly where it did."""
    from cli_exit import run_cli_captured

    from paradrogue.studies import flight_envelope as fe

    def point(kias, converged):
        cell = {"max_error_after_5s_m": 0.01, "rms_error_after_5s_m": 0.005}
        return {"airspeed_kias": kias, "altitude_ft": 2600.0, "aero_extrapolated": False,
                "seed": 1, "paper_catenary": {"below_m": 1.0},
                "passive_catenary": {"below_m": 2.0}, "envelope": {},
                "mpc": cell, "lqr-ff": cell, "passive": cell, "holds_5cm": True,
                "bound": {**cell, "converged": converged}}

    monkeypatch.setattr(fe, "flight_envelope_study", lambda *a, **k: {
        "points": [point(100.0, True), point(300.0, False)]})
    code, out, err = run_cli_captured(["flight-envelope", "--airspeeds-kias", "100,300"])
    assert code == 0, out + err
    lines = [ln for ln in out.splitlines() if "KIAS" in ln and ":" in ln]
    assert len(lines) == 2, out
    assert "(not converged)" not in lines[0] and "0.010 / 0.010" in lines[0]
    assert "0.010 (not converged) / 0.010" in lines[1]
