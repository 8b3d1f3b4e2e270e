"""Beyond the paper: Monte Carlo robustness to a plant the controller does not know.

A robustness study is a campaign (:mod:`paradrogue.campaign`, docs/campaigns.md) whose
``[vary]`` table draws plant parameters that the controller's design model keeps at their
nominal values (drogue mass, aerodynamic force/moment/control-derivative scale, actuator lag
and rate limit), the receiver's approach geometry and the turbulence intensity. It runs with
the project's run function (``paradrogue.scenarios.run:run_one``) on the local process pool
and is analysed here:

- the probability of holding 5 cm after 5 s (the campaign summary, Wilson 95 % interval);
- the distribution of ``max_error_after_5s_m`` (quantiles), more informative when few runs
  hold;
- a sensitivity ranking: Spearman's rank correlation of each varied numeric parameter with
  ``max_error_after_5s_m`` over the finished runs (with its two-sided p-value), sorted by
  magnitude. The shipped campaigns draw independent uniforms, so each rank correlation is
  the monotone part of that parameter's effect with the others averaged out.

Campaigns ship under ``paradrogue/campaign/examples/``: ``bandwidth-25-robustness.toml``
(lag-aware LQR, actuator mismatch matters) and ``worst-case-plant-uncertainty.toml`` (the
paper's worst case and LQR), and the same two (same draws) flown by the constraint-aware MPC
(``-mpc``) and by the fast compiled option lqr-ff (``-lqr-ff``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError

EXAMPLES_DIR = Path(__file__).resolve().parents[1] / "campaign" / "examples"
DEFAULT_CAMPAIGNS = ("bandwidth-25-robustness.toml", "worst-case-plant-uncertainty.toml",
                     "bandwidth-25-robustness-mpc.toml", "worst-case-plant-uncertainty-mpc.toml",
                     "bandwidth-25-robustness-lqr-ff.toml",
                     "worst-case-plant-uncertainty-lqr-ff.toml")
METRIC = "max_error_after_5s_m"


def default_campaign_paths() -> list[Path]:
    """The shipped robustness campaigns (paper LQR, MPC, lqr-ff)."""
    return [EXAMPLES_DIR / name for name in DEFAULT_CAMPAIGNS]


def sensitivity(rows: Sequence[dict[str, Any]], parameters: Sequence[str],
                metric: str = METRIC) -> list[dict[str, Any]]:
    """Spearman rank correlation of each numeric parameter with ``metric`` over the finished
    runs, sorted by |rho| (largest first). A parameter that does not vary gets rho None."""
    from scipy.stats import spearmanr

    ok = [r for r in rows if r.get("status") == "ok" and r.get(f"metric_{metric}") is not None]
    y = np.array([r[f"metric_{metric}"] for r in ok], float)
    out = []
    for name in parameters:
        vals = [r.get(f"param_{name}") for r in ok]
        if not vals or not all(isinstance(v, int | float) and not isinstance(v, bool)
                               for v in vals):
            continue
        x = np.array(vals, float)
        if len(x) < 3 or np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
            out.append({"parameter": name, "spearman_rho": None, "p_value": None,
                        "n": len(x)})
            continue
        res = spearmanr(x, y)
        out.append({"parameter": name, "spearman_rho": float(res.statistic),
                    "p_value": float(res.pvalue), "n": len(x)})
    return sorted(out, key=lambda r: -abs(r["spearman_rho"] or 0.0))


def analyse(rows: Sequence[dict[str, Any]], parameters: Sequence[str], name: str = "",
            hold_tolerance_m: float = 0.05) -> dict[str, Any]:
    """Hold probability, the distribution of the max error after 5 s, and the ranking."""
    from ..campaign.summary import summarize

    summ = summarize(list(rows), hold_tolerance_m)
    ok = [r for r in rows if r.get("status") == "ok"]
    err = [r[f"metric_{METRIC}"] for r in ok if r.get(f"metric_{METRIC}") is not None]
    from .station_keeping import median_interval

    return {"name": name, "n_runs": summ["n_runs"], "n_ok": summ["n_ok"],
            "n_failed": summ["n_failed"], "hold_tolerance_m": hold_tolerance_m,
            "hold": summ["hold"], "distribution": summ["metrics"].get(METRIC),
            "median_interval_m": median_interval(err) if err else None,
            "max_error_m": summ["metrics"].get("max_error_m"),
            "saturated_fraction": summ["metrics"].get("saturated_fraction"),
            "failures": summ["failures"]["by_type"],
            "sensitivity": sensitivity(rows, parameters),
            "max_error_after_5s_m": err}


def run_study(campaign: str | Path, n_runs: int, out_dir: str | Path, workers: int | None = None,
              resume: bool = False) -> dict[str, Any]:
    """Run (or, with ``resume``, complete) one campaign file into ``out_dir`` and analyse it:
    on the study executor installed with ``studies.pool.using`` when ``workers`` is None and
    there is one (the report's pool, or Dask), else on a local pool of ``workers`` processes
    (default one per CPU). ``out_dir`` is an ordinary campaign directory (``campaign replay``
    works)."""
    from ..campaign import LocalPoolExecutor, prepare_file, run_campaign
    from ..campaign.runner import stored_rows
    from .pool import holding_executor, installed

    path = Path(campaign)
    if not path.exists():   # a FIFO or a device: refused, named, by the read
        raise InputError("campaign", str(campaign), "no such campaign file")
    prepared = prepare_file(path)
    shared = installed() if workers is None else None
    if shared is not None:
        with holding_executor():
            run_campaign(prepared, out_dir, int(n_runs), shared, resume=resume)
    else:
        with LocalPoolExecutor(workers) as ex:
            run_campaign(prepared, out_dir, int(n_runs), ex, resume=resume)
    rows = [r for r in stored_rows(out_dir) if r["run_id"] < int(n_runs)]
    res = analyse(rows, list(prepared.spec.vary), path.stem,
                  prepared.spec.summary.hold_tolerance_m)
    res.update(campaign=str(path), scenario=prepared.spec.scenario, out_dir=str(out_dir),
               root_entropy=prepared.root)
    return res


def robustness(campaigns: Sequence[str | Path] | None, n_runs: int, out_dir: str | Path,
               workers: int | None = None, resume: bool = False) -> list[dict[str, Any]]:
    """:func:`run_study` for each campaign (default: the two shipped ones), each into
    ``out_dir/<campaign file stem>``."""
    if n_runs < 3:
        raise InputError("runs", n_runs, "a rank correlation needs at least 3 runs")
    paths = default_campaign_paths() if not campaigns else [Path(c) for c in campaigns]
    stems = [p.stem for p in paths]
    if len(set(stems)) != len(stems):
        raise InputError("campaign", stems, "campaign file names must differ (one directory "
                         "each under --out)")
    for p in paths:
        if not p.exists():
            raise InputError("campaign", str(p), "no such campaign file")
    return [run_study(p, n_runs, Path(out_dir) / p.stem, workers, resume) for p in paths]


__all__ = ["sensitivity", "analyse", "run_study", "robustness", "default_campaign_paths",
           "DEFAULT_CAMPAIGNS", "METRIC"]
