"""Controllers as objects: the scenario's built-in regulator as a Python controller, a user's
factory (``"module:function"``), and the :class:`~paradrogue.protocols.ControllerContext` a
prepared scenario hands to ``reset``."""

from __future__ import annotations

import importlib
import importlib.util
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..protocols import ControllerContext


def load_factory(ref: str, field: str = "controller.factory"):
    """The callable named by ``"module:function"`` or ``"path/to/file.py:function"``."""
    if not isinstance(ref, str) or ":" not in ref:
        raise InputError(field, ref, "must be 'module:function' or 'path.py:function'")
    mod_name, _, attr = ref.rpartition(":")
    if not mod_name or not attr:
        raise InputError(field, ref, "must be 'module:function' or 'path.py:function'")
    try:
        if mod_name.endswith(".py"):
            path = Path(mod_name)
            if not path.is_file():
                raise InputError(field, ref, f"no such file {mod_name}")
            name = f"_paradrogue_user_{abs(hash(str(path.resolve())))}"
            mod = sys.modules.get(name)
            if mod is None:
                spec = importlib.util.spec_from_file_location(name, path)
                mod = importlib.util.module_from_spec(spec)
                sys.modules[name] = mod
                spec.loader.exec_module(mod)
        else:
            mod = importlib.import_module(mod_name)
    except InputError:
        raise
    except Exception as exc:  # an import error of the user's module: name it
        raise InputError(field, ref, f"could not import {mod_name} "
                         f"({type(exc).__name__}: {exc})") from exc
    fn = getattr(mod, attr, None)
    if not callable(fn):
        raise InputError(field, ref, f"{mod_name} has no callable {attr}")
    return fn


def make_controller(ref: str, field: str = "controller.factory"):
    """Call the factory ``ref`` (no arguments) and check the result is a controller."""
    obj = load_factory(ref, field)()
    check_controller(obj, field)
    return obj


def check_controller(obj: Any, field: str = "controller") -> None:
    """A controller needs ``period_s`` > 0 and a callable ``step``."""
    if not callable(getattr(obj, "step", None)):
        raise InputError(field, type(obj).__name__,
                         "a controller needs a step(t_s, meas) -> u_cmd_deg method")
    p = getattr(obj, "period_s", None)
    try:
        ok = p is not None and math.isfinite(float(p)) and float(p) > 0.0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise InputError(f"{field}.period_s", p, "a controller needs a period_s > 0 [s]")


def context_for(prep, design_model: Any = None) -> ControllerContext:
    """The :class:`ControllerContext` of a prepared scenario (``scenarios.run.Prepared``):
    the nominal actuators of the scenario, not a campaign's mismatch."""
    sc = prep.scenario
    from .run import actuator_model

    act = actuator_model(sc)
    alpha_ref = prep.alpha_ref_rad if prep.alpha_ref_rad is not None else 0.0
    model = design_model
    if model is None and prep.regulator is not None:
        model = getattr(prep.regulator, "model", None)
    return ControllerContext(
        u_trim_deg=np.asarray(prep.u_trim_deg, float).copy(),
        travel_deg=(float(act.u_min_deg), float(act.u_max_deg)),
        period_s=float(sc.controller.period_s),
        dt_s=float(sc.run.dt_s),
        reference_ned_m=np.asarray(prep.reference_ned_m, float).copy(),
        alpha_ref_rad=float(alpha_ref),
        actuator_tau_s=float(act.tau_s),
        actuator_rate_deg_s=float(act.rate_max_deg_s),
        duration_s=float(sc.run.duration_s),
        design_model=model,
        extras={"scenario": sc, "seed": prep.seed, "gust_series": prep.gust_series,
                "forebody": prep.forebody},
    )


__all__ = ["load_factory", "make_controller", "check_controller", "context_for"]
