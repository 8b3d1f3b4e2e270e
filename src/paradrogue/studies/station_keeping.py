"""Station keeping at the physical limit (beyond the paper; docs/closed_loop.md): every
controller of the project against the clairvoyant bound, per case and seed.

Cases (the paper's closed-loop studies, Sec. IV):

- ``worst-case``: Fig. 12, 1 m offset, moderate turbulence, the F-18 approach, ideal actuators;
- ``worst-case-15``: the same with 15 deg/s actuators (the paper: "15 deg/s suffices");
- ``bandwidth-50`` / ``-25`` / ``-10``: light turbulence and the forebody with lagged,
  rate-limited actuators (the paper: 5 cm, more slowly at 10 deg/s).

Designs: the paper's LQR (``lqr-paper``, ``-lag`` with lagged actuators), the hose LQR
(``lqr-hose(-lag)``), the constraint-aware MPC (``mpc``) and the fast compiled option
(``lqr-ff(-lag)``). Figures of merit: RMS and max of |e| over t >= 5 s
(``rms_error_after_5s_m``, ``max_error_after_5s_m``), medians over seeds of the per-seed
figures. The bound (``studies.bound``) is the smallest error an open-loop command sequence
reaches with the whole gust and forebody record known in advance: no causal controller can
do better, so the gap to it is what better control could still buy.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, NamedTuple

import numpy as np

from ..campaign.summary import wilson_interval
from ..errors import InputError
from ..memo import BoundedCache
from ..metrics import HOLD_TOLERANCE_M

CASES: dict[str, tuple[str, float | None]] = {
    "worst-case": ("worst-case", None),
    "worst-case-15": ("worst-case", 15.0),
    "bandwidth-50": ("bandwidth-50", None),
    "bandwidth-25": ("bandwidth-25", None),
    "bandwidth-10": ("bandwidth-10", None),
}


class ErrorTargets(NamedTuple):
    """A case's station-keeping targets [m]: the medians over seeds 1-6 of the RMS and of
    the largest ball-joint error after 5 s (None: no target)."""

    rms_after_5s_m: float | None
    max_after_5s_m: float | None


TARGETS: dict[str, ErrorTargets] = {
    "worst-case": ErrorTargets(rms_after_5s_m=0.08, max_after_5s_m=0.35),
    "worst-case-15": ErrorTargets(rms_after_5s_m=0.15, max_after_5s_m=None),
    "bandwidth-50": ErrorTargets(rms_after_5s_m=0.02, max_after_5s_m=0.05),
    "bandwidth-25": ErrorTargets(rms_after_5s_m=0.04, max_after_5s_m=None),
    "bandwidth-10": ErrorTargets(rms_after_5s_m=0.10, max_after_5s_m=0.25),
}
PAPER_CLAIMS = {
    "worst-case": "within 5 cm within 5 s (Fig. 12)",
    "worst-case-15": "15 deg/s suffices for the worst case",
    "bandwidth-50": "settles within 5 cm (light turbulence + forebody)",
    "bandwidth-25": "settles within 5 cm",
    "bandwidth-10": "still settles within 5 cm, more slowly",
}
DESIGN_FAMILIES = ("lqr-paper", "lqr-hose", "mpc", "lqr-ff")
SEEDS = (1, 2, 3, 4, 5, 6)


def case_scenario(case: str):
    """The scenario of a case (module docstring)."""
    from ..scenarios.overrides import with_rate_limit
    from ..scenarios.run import resolve_scenario

    if case not in CASES:
        raise InputError("case", case, f"must be one of {', '.join(CASES)}")
    name, rate = CASES[case]
    sc = resolve_scenario(name)
    return sc if rate is None else with_rate_limit(sc, rate)


def design_name(family: str, lagged: bool) -> str:
    """The design of a family for ideal or lagged actuators (MPC handles both)."""
    if family not in DESIGN_FAMILIES:
        raise InputError("design", family, f"must be one of {', '.join(DESIGN_FAMILIES)}")
    if family == "mpc" or not lagged:
        return family
    return f"{family}-lag"


def case_with_design(case: str, family: str, turbulence_scale: float = 1.0):
    """The case's scenario flown by ``family`` (``turbulence_scale`` multiplies the record)."""
    from ..scenarios.overrides import with_design

    sc = case_scenario(case)
    sc = with_design(sc, design_name(family, sc.actuators.dynamics != "ideal"))
    if turbulence_scale != 1.0:
        sc = sc.with_changes({"turbulence": {"scale": float(turbulence_scale)}})
    return sc


def run_metrics(sc, seed: int, overrides: dict | None = None) -> dict[str, Any]:
    """The metrics of one run of ``sc`` (scenarios.run.prepare with campaign overrides)."""
    from ..metrics import metrics
    from ..scenarios.run import prepare, simulate_prepared

    res, wall = simulate_prepared(prepare(sc, int(seed), None, overrides))
    m = metrics(res)
    m["wall_time_s"] = wall
    return m


def _median(v: Sequence[float | None]) -> float | None:
    x = [a for a in v if a is not None and math.isfinite(a)]
    return float(np.median(x)) if x else None


def controller_runs(case: str, seeds: Sequence[int] = SEEDS,
                    families: Sequence[str] = DESIGN_FAMILIES, turbulence_scale: float = 1.0,
                    progress: Callable[[str], None] | None = None
                    ) -> dict[str, list[dict[str, Any]]]:
    """Per design family, the per-seed metrics of ``case`` (the runs on the executor of
    ``studies.pool``, when one is installed)."""
    _check_families(case, families)
    if progress is not None:
        progress(f"{case} {', '.join(families)}")
    calls = [(case, fam, float(turbulence_scale), int(s)) for fam in families for s in seeds]
    runs = iter(design_runs(calls, f"{case} runs"))
    return {fam: [next(runs) for _ in seeds] for fam in families}


def _check_families(case: str, families: Sequence[str]) -> None:
    """Raise the InputError of a bad case or family here, before any pooled run (a worker
    would report it as a failed call)."""
    for fam in families:
        case_with_design(case, fam)


def _design_run(case: str, family: str, turbulence_scale: float, seed: int,
                overrides: dict | None = None) -> dict[str, Any]:
    """:func:`run_metrics` of ``case`` flown by ``family`` (one call of a pooled study)."""
    return run_metrics(case_with_design(case, family, turbulence_scale), seed, overrides)


# the metrics of the design runs made so far within :func:`shared_runs`: the studies of a
# report ask for many of the same runs (the table's seeds again in the seed distribution,
# the unit scale of the turbulence sweep); a run is a pure function of its arguments
_RUNS: ContextVar[BoundedCache | None] = ContextVar("paradrogue_shared_runs", default=None)


@contextmanager
def shared_runs() -> Iterator[None]:
    """Within the block, :func:`design_runs` makes each run once (the studies of one report
    section share them); outside, every call runs."""
    token = _RUNS.set(BoundedCache(4096))
    try:
        yield
    finally:
        _RUNS.reset(token)


def _run_key(call: Sequence[Any]) -> tuple:
    case, family, scale, seed, *rest = call
    over = rest[0] if rest else None
    return (str(case), str(family), float(scale), int(seed),
            None if not over else tuple(sorted((str(k), repr(v)) for k, v in over.items())))


def design_runs(calls: Sequence[Sequence[Any]], label: str | None = None,
                extra: Sequence[tuple[Callable, Sequence[Any]]] = ()) -> list[Any]:
    """``[_design_run(*c) for c in calls]`` in one ``studies.pool`` map, after the ``extra``
    calls (whose results come first). Within :func:`shared_runs` each run is made once (a
    repeated one is a copy of the first one's metrics, ``wall_time_s`` included)."""
    from .pool import run_calls

    memo = _RUNS.get()
    if memo is None:
        return run_calls(list(extra) + [(_design_run, tuple(c)) for c in calls],
                         label or "design runs")
    keys = [_run_key(c) for c in calls]
    got = {k: memo.get(k) for k in keys}  # taken now: storing may empty a full cache
    missing = [k for k, m in got.items() if m is None]
    first = dict(zip(keys, calls, strict=True))
    res = run_calls(list(extra) + [(_design_run, tuple(first[k])) for k in missing],
                    label or "design runs")
    for k, m in zip(missing, res[len(extra):], strict=True):
        got[k] = m
        memo.put(k, m)
    return list(res[:len(extra)]) + [dict(got[k]) for k in keys]


def _bound_one(case: str, seed: int, turbulence_scale: float, minimax: bool
               ) -> dict[str, Any]:
    from .bound import bound_summary

    sc = case_scenario(case)
    if turbulence_scale != 1.0:
        sc = sc.with_changes({"turbulence": {"scale": float(turbulence_scale)}})
    b = bound_summary(sc, int(seed), minimax=minimax)
    b.pop("variants", None)
    return b


BoundKey = tuple[str, int, float, bool]  # (case, seed, turbulence scale, minimax)
_BOUNDS: dict[BoundKey, dict[str, Any]] = {}
_BOUNDS_BUSY: set[BoundKey] = set()  # being computed by some thread of this process
_BOUNDS_COND = threading.Condition()


def _stored(key: BoundKey) -> dict[str, Any] | None:
    """The stored bound answering ``key`` (a minimax solution also answers a QP-only
    request), else None."""
    hit = _BOUNDS.get(key)
    return hit if hit is not None else _BOUNDS.get((*key[:3], True))


def _busy(key: BoundKey) -> bool:
    """Whether some thread is computing a bound that answers ``key``."""
    return key in _BOUNDS_BUSY or (*key[:3], True) in _BOUNDS_BUSY


def _claim_bounds(keys: Sequence[BoundKey]) -> list[BoundKey]:
    """The ``keys`` this caller is to compute: neither stored nor being computed by another
    thread (the report's sections run side by side and share the bounds); they are marked
    busy until :func:`_store_bounds` releases them."""
    with _BOUNDS_COND:
        mine = [k for k in dict.fromkeys(keys) if _stored(k) is None and not _busy(k)]
        _BOUNDS_BUSY.update(mine)
        return mine


def _store_bounds(claimed: Sequence[BoundKey], values: Sequence[dict[str, Any]]) -> None:
    """Store the computed ``values`` of the first keys of ``claimed`` and release every
    claim (the rest failed: a waiting thread computes them itself)."""
    with _BOUNDS_COND:
        for k, v in zip(claimed, values, strict=False):
            _BOUNDS[k] = v
        _BOUNDS_BUSY.difference_update(claimed)
        _BOUNDS_COND.notify_all()


def _bound_of(key: BoundKey) -> dict[str, Any]:
    """The bound of ``key``: stored, or waited for while another thread computes it, or
    (that thread failed) computed here."""
    from .pool import check_cancelled

    with _BOUNDS_COND:
        while _stored(key) is None and _busy(key):
            _BOUNDS_COND.wait(0.2)
            check_cancelled()
        hit = _stored(key)
    if hit is not None:
        return hit
    mine = _claim_bounds([key])
    values: list[dict[str, Any]] = []
    try:
        if mine:
            values.append(_bound_one(*key))
    finally:
        _store_bounds(mine, values)
    return _bound_of(key)


def bound_runs(case: str, seeds: Sequence[int] = SEEDS, turbulence_scale: float = 1.0,
               progress: Callable[[str], None] | None = None, workers: int | None = None,
               minimax: bool = True) -> list[dict[str, Any]]:
    """The clairvoyant bound of ``case`` per seed (studies.bound; both variants, or the QP
    only with ``minimax = False``), computed in ``workers`` processes (default: one per CPU,
    at most one per seed) and kept for the rest of this process (the report's sections share
    them; a bound another thread is computing is waited for, not computed twice)."""
    import os

    from .pool import map_calls

    keys = [(case, int(s), float(turbulence_scale), bool(minimax)) for s in seeds]
    todo = _claim_bounds(keys)
    res: list[dict[str, Any]] = []
    try:
        if progress is not None and todo:
            progress(f"{case} bound, seeds {', '.join(str(k[1]) for k in todo)}")
        res = map_calls(_bound_one, todo, f"{case} bound",
                        workers=min(len(todo), workers or os.cpu_count() or 1))
    finally:
        _store_bounds(todo, res)
    return [_bound_of(k) for k in keys]


def summarise(runs: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Medians of the per-seed RMS and max after 5 s, and the hold fraction (max <= 5 cm)."""
    mx = [r["max_error_after_5s_m"] for r in runs]
    return {"median_rms_error_after_5s_m": _median([r["rms_error_after_5s_m"] for r in runs]),
            "median_max_error_after_5s_m": _median(mx),
            "hold_fraction": float(np.mean([m is not None and m <= HOLD_TOLERANCE_M
                                            for m in mx])) if mx else None,
            "n": len(runs)}


def verdict(case: str, best: dict[str, Any], bound: dict[str, Any] | None) -> str:
    """The case's verdict against its station-keeping targets (:data:`TARGETS`), with the
    bound's reading."""
    t_rms, t_max = TARGETS[case]
    parts = []
    met = True
    if t_rms is not None:
        ok = best["median_rms_error_after_5s_m"] <= t_rms
        met &= ok
        parts.append(f"RMS {'met' if ok else 'missed'}")
    if t_max is not None:
        ok = best["median_max_error_after_5s_m"] <= t_max
        met &= ok
        parts.append(f"max {'met' if ok else 'missed'}")
    if bound is not None and not met:
        b_rms = bound.get("median_rms_error_after_5s_m")
        b_max = bound.get("median_max_error_after_5s_m")
        impossible = (t_rms is not None and b_rms is not None and b_rms > t_rms) or \
            (t_max is not None and b_max is not None and b_max > t_max)
        parts.append("the bound is above the target: physically out of reach" if impossible
                     else "the bound is below the target: reachable with foresight")
    return ", ".join(parts)


def station_keeping_table(seeds: Sequence[int] = SEEDS, cases: Sequence[str] = tuple(CASES),
                          families: Sequence[str] = DESIGN_FAMILIES, with_bound: bool = True,
                          progress: Callable[[str], None] | None = None,
                          minimax_cases: Sequence[str] | None = None,
                          bound_cases: Sequence[str] | None = None) -> list[dict]:
    """One row per case: the paper's claim, the targets, the bound and every design (medians
    of per-seed figures), the per-seed gap of each design to the bound, the verdict of the
    best design (the smallest median RMS). ``minimax_cases`` (default: all) get the bound's
    minimax variant; the others the QP's max (an upper estimate of the smallest max).
    ``bound_cases`` (default: all): the cases that get the bound when ``with_bound``. Every
    closed-loop run and bound of the table is one call of a single ``studies.pool`` map
    (the bounds first: the longest)."""
    def with_b(case):
        return with_bound and (bound_cases is None or case in bound_cases)

    def mm_of(case):
        return minimax_cases is None or case in minimax_cases

    for case in cases:
        _check_families(case, families)
    todo = _claim_bounds([(case, int(s), 1.0, mm_of(case)) for case in cases if with_b(case)
                          for s in seeds])
    if progress is not None:
        progress(f"{', '.join(cases)}: runs and bounds")
    calls = [(case, fam, 1.0, int(s)) for case in cases for fam in families for s in seeds]
    res: list[Any] = []
    try:
        res = design_runs(calls, "station keeping runs and bounds",
                          extra=[(_bound_one, k) for k in todo])
    finally:
        _store_bounds(todo, res[:len(todo)])
    done = iter(res[len(todo):])
    all_runs = {case: {fam: [next(done) for _ in seeds] for fam in families} for case in cases}
    rows = []
    for case in cases:
        runs = all_runs[case]
        designs = {f: summarise(r) for f, r in runs.items()}
        row: dict[str, Any] = {"case": case, "paper_claim": PAPER_CLAIMS[case],
                               "target_rms_m": TARGETS[case][0],
                               "target_max_m": TARGETS[case][1], "seeds": list(seeds),
                               "designs": designs,
                               "per_seed": {f: [{"seed": s, "rms": r["rms_error_after_5s_m"],
                                                 "max": r["max_error_after_5s_m"]}
                                                for s, r in zip(seeds, rr, strict=True)]
                                            for f, rr in runs.items()}}
        bound = None
        if with_b(case):
            mm = mm_of(case)
            b = bound_runs(case, seeds, progress=progress, minimax=mm)
            bound = {"median_rms_error_after_5s_m": _median([x["rms_error_after_5s_m"]
                                                             for x in b]),
                     "median_max_error_after_5s_m": _median([x["max_error_after_5s_m"]
                                                             for x in b]),
                     "per_seed": [{"seed": s, "rms": x["rms_error_after_5s_m"],
                                   "max": x["max_error_after_5s_m"],
                                   "predicted_rms": x["predicted_rms_error_after_5s_m"],
                                   "converged": x["converged"], "solve_time_s":
                                   x["solve_time_s"]} for s, x in zip(seeds, b, strict=True)],
                     "max_variant": "minimax" if mm else "rms"}
            row["gap_rms_m"] = {f: [r["rms_error_after_5s_m"] - x["rms_error_after_5s_m"]
                                    for r, x in zip(rr, b, strict=True)]
                                for f, rr in runs.items()}
        row["bound"] = bound
        best = min(designs, key=lambda f: designs[f]["median_rms_error_after_5s_m"])
        row["best_design"] = best
        row["verdict"] = verdict(case, designs[best], bound)
        rows.append(row)
    return rows


def turbulence_scale_sweep(scales: Sequence[float] = (0.1, 0.25, 0.5, 0.75, 1.0, 1.5),
                           seeds: Sequence[int] = SEEDS, case: str = "worst-case",
                           families: Sequence[str] = DESIGN_FAMILIES, with_bound: bool = True,
                           progress: Callable[[str], None] | None = None,
                           bound_seeds: Sequence[int] | None = None,
                           minimax: bool = True) -> dict[str, Any]:
    """Median RMS / max after 5 s against the turbulence scale (the record times s) for the
    bound (on ``bound_seeds``, default ``seeds``) and each design."""
    rows = []
    for s in scales:
        runs = controller_runs(case, seeds, families, s, progress)
        row = {"turbulence_scale": float(s), "designs": {f: summarise(r)
                                                         for f, r in runs.items()}}
        if with_bound:
            b = bound_runs(case, seeds if bound_seeds is None else bound_seeds, s, progress,
                           minimax=minimax)
            row["bound"] = {"median_rms_error_after_5s_m": _median(
                [x["rms_error_after_5s_m"] for x in b]), "median_max_error_after_5s_m":
                _median([x["max_error_after_5s_m"] for x in b])}
        rows.append(row)
    return {"case": case, "seeds": list(seeds), "rows": rows,
            "bound_seeds": list(seeds if bound_seeds is None else bound_seeds)}


def preview_study(previews_s: Sequence[float] = (0.0, 0.45, 0.7, 1.0, 2.0),
                  seeds: Sequence[int] = SEEDS, case: str = "worst-case"
                  ) -> list[dict[str, Any]]:
    """MPC with ``p`` seconds of gust foresight (0; 0.45 s, the hose transit of frozen
    turbulence a tanker air-data sensor at the hose exit could measure; 0.7 and 1 s, the
    foresight the worst-case target needs, docs/closed_loop.md; the whole 2 s horizon)."""
    from .pool import map_calls

    case_with_design(case, "mpc")  # a bad case: raise here, not in a worker
    res = iter(map_calls(_preview_run, [(case, float(p), int(s)) for p in previews_s
                                         for s in seeds], "preview runs"))
    out = []
    for p in previews_s:
        runs = [next(res) for _ in seeds]
        out.append({"preview_s": float(p), **summarise(runs),
                    "per_seed_max_m": [r["max_error_after_5s_m"] for r in runs]})
    return out


def _preview_run(case: str, preview_s: float, seed: int) -> dict[str, Any]:
    sc = case_with_design(case, "mpc").with_changes({"controller": {"preview_s": preview_s}})
    return run_metrics(sc, seed)


def committed_error(case: str, family: str, seed: int,
                    leads_s: Sequence[float] = (0.5, 1.0, 1.5, 2.0, 3.0),
                    tail_s: float = 1.0, max_iterations: int = 20, tol: float = 0.02
                    ) -> dict[str, Any]:
    """When was a causal design's largest error decided? From the state the design's
    closed loop was in ``p`` s before its largest error after 5 s (at ``t_max``), the
    clairvoyant bound's minimax variant (control.bound, ``t0_s``): the smallest max error
    over [max(t0, 5 s), t_max + ``tail_s``] that any command sequence from that state reaches
    with the gusts and the receiver known in advance. Warm-started from the design's own
    commands (their open-loop replay is the closed loop itself, to rounding). Where the
    design's joint stays stuck over the window the optimiser keeps it stuck (control.bound,
    ``keep_stuck``: a smooth problem); where it slips (``design_slips``) the optimiser works
    on the stick-slip plant itself, starting from the design's own trajectory, since a
    stuck-joint optimisation would start from another one. ``committed_max_m`` is the
    smaller of the optimiser's replayed max and the design's, both reached by a command
    sequence from that state: a local optimum, like the bound, so an upper estimate of the
    smallest reachable max.

    If even that exceeds a target at lead p, the miss was committed at least p s before it
    showed: only a command placed earlier, i.e. knowledge of the gust to come, avoids it.

    ``pair_authority_at_t0`` is the larger of the two opposing pairs' command difference at
    t0 over the travel span (1: the pair at opposite stops, no further force).

    Returns ``{case, design, seed, t_max_s, max_error_after_5s_m, leads: [{lead_s, t0_s,
    error_at_t0_m, pair_authority_at_t0, design_slips, design_max_m, bound_max_m,
    committed_max_m, converged, iterations}]}``.
    """
    from ..control.bound import clairvoyant_bound, plant_travel_deg
    from ..dynamics.friction import MODE_STICK
    from ..dynamics.records import DiagView
    from ..scenarios.run import integrate_prepared, prepare

    sc = case_with_design(case, family)
    prep = prepare(sc, int(seed))
    raw = integrate_prepared(prep)
    T, dt = sc.controller.period_s, prep.integration_dt_s
    n_ctrl = int(round(T / dt))
    t = raw.t_s
    if t.size < 2 or abs((t[1] - t[0]) - dt) > 1e-9:
        raise InputError("run.record_every", sc.run.record_every,
                         "committed_error needs a record at every integration step")
    err = DiagView(raw.diag).joint_ned_m[:, 1:3] - np.asarray(prep.reference_ned_m)[1:3]
    mag = np.hypot(err[:, 0], err[:, 1])
    win = t >= 5.0 - 1e-9
    i_max = int(np.flatnonzero(win)[np.argmax(mag[win])])
    t_max = float(t[i_max])
    t_end = float(t[-1])
    u_lo, u_hi = plant_travel_deg(prep.plant)
    out = {"case": case, "design": design_name(family, sc.actuators.dynamics != "ideal"),
           "seed": int(seed), "t_max_s": t_max, "max_error_after_5s_m": float(mag[i_max]),
           "leads": []}
    for p in leads_s:
        k0 = int(math.floor((t_max - float(p)) / T + 1e-9)) * n_ctrl  # on a control sample
        k0 = max(0, k0)
        n_per = int(math.ceil((min(t_max + tail_s, t_end) - t[k0]) / T - 1e-9))
        n_per = min(n_per, (t.size - 1 - k0) // n_ctrl)
        k1 = k0 + n_per * n_ctrl
        w0 = max(float(t[k0]), 5.0)
        stick = bool(raw.mode[k0] == MODE_STICK or (k0 > 0 and raw.mode[k0 - 1] == MODE_STICK))
        u_seq = raw.u_cmd_deg[k0:k1:n_ctrl]
        in_w = (t[k0:k1 + 1] >= w0 - 1e-9)
        design_max = float(mag[k0:k1 + 1][in_w].max())
        slips = bool(np.any(raw.mode[k0:k1 + 1] != MODE_STICK))
        b = clairvoyant_bound(prep.plant, raw.x[k0], prep.reference_ned_m, n_per * T, dt, T,
                              u_seq, variant="minimax", window_s=w0, t0_s=float(t[k0]),
                              stick_at_start=stick, max_iterations=max_iterations, tol=tol,
                              keep_stuck=not slips, substeps=prep.substeps)
        uc = raw.u_cmd_deg[k0]
        pair = max(abs(uc[0] - uc[2]), abs(uc[1] - uc[3])) / (u_hi - u_lo)
        out["leads"].append({"lead_s": float(p), "t0_s": float(t[k0]),
                             "error_at_t0_m": float(mag[k0]),
                             "pair_authority_at_t0": float(pair), "design_slips": slips,
                             "design_max_m": design_max,
                             "bound_max_m": b.replay_max_error_after_5s_m,
                             "committed_max_m": min(design_max, b.replay_max_error_after_5s_m),
                             "converged": b.converged, "iterations": b.iterations})
    return out


def committed_study(case: str = "worst-case", families: Sequence[str] = ("mpc", "lqr-ff"),
                    seeds: Sequence[int] = SEEDS,
                    leads_s: Sequence[float] = (1.0, 1.5, 2.0, 3.0),
                    progress: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """:func:`committed_error` per design and seed, and per lead the median over the seeds
    of the committed max against the case's max target: the lead by which the design's
    trajectory must have changed for the median to be reachable at all."""
    from .pool import map_calls

    _check_families(case, families)
    tgt = TARGETS[case][1]
    out = []
    res = iter(map_calls(committed_error, [(case, fam, int(s), tuple(leads_s))
                                           for fam in families for s in seeds],
                         f"{case} committed error"))
    for fam in families:
        if progress is not None:
            progress(f"{case} {fam} committed error")
        per = [next(res) for _ in seeds]
        med = [_median([r["leads"][i]["committed_max_m"] for r in per])
               for i in range(len(leads_s))]
        out.append({"case": case, "design": per[0]["design"], "target_max_m": tgt,
                    "seeds": [int(s) for s in seeds], "leads_s": [float(p) for p in leads_s],
                    "median_max_error_after_5s_m": _median([r["max_error_after_5s_m"]
                                                            for r in per]),
                    "median_committed_max_m": med, "per_seed": per})
    return out


def median_interval(x: Sequence[float], n_boot: int = 2000, seed: int = 0
                    ) -> tuple[float, float]:
    """Bootstrap 95 % interval of the median (percentile method, fixed seed)."""
    a = np.asarray([v for v in x if v is not None], float)
    if a.size == 0:
        return (math.nan, math.nan)
    rng = np.random.default_rng(seed)
    meds = np.median(rng.choice(a, size=(n_boot, a.size), replace=True), axis=1)
    return (float(np.percentile(meds, 2.5)), float(np.percentile(meds, 97.5)))


def lag_mismatch_sweep(factors: Sequence[float] = (0.5, 0.75, 1.0, 1.25, 1.5),
                       seeds: Sequence[int] = tuple(range(1, 21)), case: str = "bandwidth-25",
                       families: Sequence[str] = ("mpc", "lqr-ff"),
                       progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """The plant's actuator lag ``factor`` x the design's (the paper leaves robustness to its
    lag assumption to future work): per design and factor, P(hold 5 cm after 5 s) with the
    Wilson interval and the median max error after 5 s with a bootstrap interval."""
    _check_families(case, families)
    rows = []
    res = iter(design_runs([(case, fam, 1.0, int(s), {"actuator_tau_mismatch": float(f)})
                            for fam in families for f in factors for s in seeds],
                           f"{case} lag mismatch runs"))
    for fam in families:
        for f in factors:
            if progress is not None:
                progress(f"{case} {fam} lag x{f:g}")
            runs = [next(res) for _ in seeds]
            mx = [r["max_error_after_5s_m"] for r in runs]
            k = sum(m <= HOLD_TOLERANCE_M for m in mx)
            rows.append({"design": fam, "lag_factor": float(f), "n": len(mx),
                         "hold_probability": k / len(mx),
                         "hold_interval": wilson_interval(k, len(mx)),
                         "median_max_error_after_5s_m": float(np.median(mx)),
                         "median_interval_m": median_interval(mx),
                         "median_rms_error_after_5s_m": float(np.median(
                             [r["rms_error_after_5s_m"] for r in runs]))})
    return {"case": case, "seeds": list(seeds), "rows": rows}


def seed_distribution(cases: Sequence[str] = tuple(CASES),
                      seeds: Sequence[int] = tuple(range(1, 101)),
                      families: Sequence[str] = ("mpc", "lqr-ff"), sample_size: int = len(SEEDS),
                      n_boot: int = 4000, progress: Callable[[str], None] | None = None
                      ) -> list[dict[str, Any]]:
    """Whether the verdicts hold beyond the targets' six seeds: per case and design, the median
    of the per-seed RMS and max after 5 s over ``seeds`` with bootstrap 95 % intervals, and
    the chance that the median of ``sample_size`` seeds drawn at random from the same
    distribution (resampled with replacement from these seeds, fixed generator) misses each
    target: how unusual a miss on ``sample_size`` seeds is."""
    if sample_size < 1:
        raise InputError("sample_size", sample_size, "must be at least 1")
    rows = []
    for case in cases:
        t_rms, t_max = TARGETS[case]
        runs = controller_runs(case, seeds, families, progress=progress)
        for fam, rr in runs.items():
            row: dict[str, Any] = {"case": case, "design": fam, "n": len(rr),
                                   "target_rms_m": t_rms, "target_max_m": t_max}
            rng = np.random.default_rng(0)
            for key, tgt in (("rms_error_after_5s_m", t_rms), ("max_error_after_5s_m", t_max)):
                x = np.asarray([r[key] for r in rr], float)
                row[f"median_{key}"] = float(np.median(x))
                row[f"median_{key}_interval"] = median_interval(x, n_boot)
                row[f"values_{key}"] = x.tolist()
                if tgt is not None:
                    meds = np.median(rng.choice(x, size=(n_boot, sample_size)), axis=1)
                    row[f"p_sample_median_misses_{key}"] = float(np.mean(meds > tgt))
                    row[f"share_of_seeds_within_{key}"] = float(np.mean(x <= tgt))
            rows.append(row)
    return rows


__all__ = ["CASES", "TARGETS", "PAPER_CLAIMS", "DESIGN_FAMILIES", "SEEDS", "case_scenario",
           "design_name", "case_with_design", "run_metrics", "controller_runs", "bound_runs",
           "summarise", "verdict", "station_keeping_table", "turbulence_scale_sweep",
           "preview_study", "wilson_interval", "median_interval", "lag_mismatch_sweep",
           "seed_distribution", "committed_error", "committed_study", "design_runs",
           "shared_runs"]
