"""The public Python API (re-exported at :mod:`paradrogue`); the CLI is a thin layer over it.

>>> import paradrogue as pd
>>> sc = pd.load_scenario("worst-case")              # a builtin name or a TOML path
>>> sc5 = sc.with_changes({"hose": {"links": 5}})     # validated exactly like a file
>>> res = pd.simulate(sc, seed=3)                     # a SimulationResult
>>> res.metrics["max_error_after_5s_m"], res["t_s"], res.names
>>> res_open = pd.simulate(sc, seed=3, control=False)
>>> ctl = pd.controller_for(sc)                       # the built-in regulator as an object
>>> res_py = pd.simulate(sc, seed=3, controller=ctl)  # the same run through the Python path
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .results import SimulationResult
from .scenarios.schema import Scenario


def load_scenario(ref: str | Path) -> Scenario:
    """A builtin scenario by name (``"worst-case"``, see :func:`builtin_scenarios`) or a TOML
    file; raises :class:`paradrogue.errors.InputError` naming the field of a bad one."""
    from .scenarios.run import resolve_scenario

    return resolve_scenario(ref)


def builtin_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package."""
    from .scenarios.run import builtin_names

    return builtin_names()


def simulate(scenario: Scenario | str | Path, seed: int | None = None,
             control: bool | None = None, controller: Any = None,
             aero: Any = None) -> SimulationResult:
    """Run a scenario; returns the :class:`~paradrogue.results.SimulationResult` (channels
    with units, ``.metrics``, ``.meta``; the integration's wall time in
    ``meta["wall_time_s"]``).

    Parameters
    ----------
    scenario : a :class:`Scenario`, a builtin name or a TOML path.
    seed : the turbulence seed (default: the scenario's ``turbulence.seed``).
    control : False runs the controller-off case (struts held at the trim setting).
    controller : any object with ``period_s`` and ``step(t_s, meas) -> u_cmd_deg``
        (optionally ``reset(ctx)``; :mod:`paradrogue.protocols`), replacing the scenario's
        design; it runs between compiled segments of one period.
    aero : a drogue aero model object (:mod:`paradrogue.aero.models`: anything with
        ``coefficients(u_deg, alpha_deg, beta_deg)``) used for the plant, statics and design,
        in place of ``[drogue] aero``.
    """
    from .scenarios.run import run_scenario

    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    if aero is not None:
        sc = with_aero(sc, aero)
    res, wall = run_scenario(sc, seed, control, controller=controller)
    res.meta["wall_time_s"] = wall
    return res


def with_aero(scenario: Scenario, aero: Any) -> Scenario:
    """``scenario`` with the drogue aero model ``aero`` (an object, registered in this
    process as ``"registered:..."``, or a reference string such as ``"fit:PATH"``)."""
    from .aero.models import register_aero

    ref = aero if isinstance(aero, str) else register_aero(f"api-{id(aero):x}", aero)
    return scenario.with_changes({"drogue": {"aero": ref}})


def controller_for(scenario: Scenario | str | Path, seed: int | None = None):
    """The scenario's built-in controller as a :mod:`paradrogue.protocols` object."""
    from .scenarios.run import controller_for as _controller_for

    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    return _controller_for(sc, seed)


__all__ = ["load_scenario", "builtin_scenarios", "simulate", "controller_for", "with_aero",
           "SimulationResult", "Scenario"]
