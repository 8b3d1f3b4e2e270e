"""paradrogue: reference implementation of an actively controlled aerial-refueling drogue.

Implements Kuk & co.'s "Controllable Drogue for Automated Aerial Refueling"
(J. Aircraft, DOI 10.2514/1.44758). SI units inside; the paper's imperial data are
converted once, in :mod:`paradrogue.paper`.

The public API (:mod:`paradrogue.api`)::

    import paradrogue as pdg
    sc = pdg.load_scenario("worst-case")
    res = pdg.simulate(sc, seed=3)
    res.metrics["max_error_after_5s_m"]

A controller of your own is any object with ``period_s`` and ``step(t_s, meas)``
(:mod:`paradrogue.protocols`): ``pdg.simulate(sc, controller=obj)``.
"""

__version__ = "0.1.0"

from . import compile_lock as _compile_lock  # noqa: E402

_compile_lock.install()  # before any kernel compiles: one compile per kernel across processes

from .api import (  # noqa: E402
    Scenario,
    SimulationResult,
    animate,
    builtin_scenarios,
    controller_for,
    envelope,
    linearize,
    load_scenario,
    margins,
    save_mat,
    simulate,
    trim,
    with_aero,
)
from .protocols import Controller, ControllerContext, Measurement  # noqa: E402

__all__ = ["__version__", "load_scenario", "builtin_scenarios", "simulate", "controller_for",
           "with_aero", "margins", "linearize", "save_mat", "trim", "envelope", "animate",
           "campaign", "Scenario", "SimulationResult", "Controller", "ControllerContext",
           "Measurement"]


def __getattr__(name: str):
    # ``pdg.campaign``: the campaign package, callable as pdg.campaign(spec, runs=..., out=...)
    # (imported on first use: it brings pyarrow and the process pool)
    if name == "campaign":
        import importlib

        return importlib.import_module(".campaign", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

