"""The clairvoyant bound per seed (docs/closed_loop.md, "The clairvoyant bound").

Prints, per scenario and seed: the QP's predicted and replayed RMS and max error after 5 s,
the minimax variant's predicted and replayed max, iterations, solve time, convergence, and
the paper-weight LQR (closed loop, same seed) for comparison.

    PYTHONPATH=src python benchmarks/bound_seeds.py                       # worst-case, 1-6
    PYTHONPATH=src python benchmarks/bound_seeds.py --scenario bandwidth-50 --seeds 1-6
    PYTHONPATH=src python benchmarks/bound_seeds.py --json out.json
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from paradrogue.scenarios.run import resolve_scenario, run_scenario
from paradrogue.studies.bound import bound_summary
from paradrogue.studies.closed_loop import metrics


def _seeds(text: str) -> list[int]:
    if "-" in text:
        a, b = text.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(x) for x in text.split(",")]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", default=None,
                    help="builtin name or TOML file (repeatable; default worst-case)")
    ap.add_argument("--seeds", default="1-6", help="e.g. 1-6 or 1,3,5")
    ap.add_argument("--json", dest="json_file", default=None, help="also write rows as JSON")
    args = ap.parse_args()
    rows = []
    hdr = (f"{'scenario':<14}{'seed':>5} | {'QP rms pred':>11} {'replay':>8} {'max':>7} | "
           f"{'LP max pred':>11} {'replay':>8} | {'it':>5} {'time s':>11} conv | "
           f"{'LQR rms':>8} {'LQR max':>8}")
    print(hdr)
    print("-" * len(hdr))
    for name in args.scenario or ["worst-case"]:
        sc = resolve_scenario(name)
        for seed in _seeds(args.seeds):
            s = bound_summary(sc, seed)
            res, _ = run_scenario(sc, seed)
            t = res.t_s
            after = t >= 5.0 - 1e-9
            lqr_rms = float(np.sqrt(np.mean(res["error_m"][after] ** 2)))
            lqr_max = metrics(res)["max_error_after_5s_m"]
            r, m = s["variants"]["rms"], s["variants"]["minimax"]
            print(f"{sc.name:<14}{seed:>5} | {r['predicted_rms_error_after_5s_m']:>11.4f} "
                  f"{r['replay_rms_error_after_5s_m']:>8.4f} "
                  f"{r['replay_max_error_after_5s_m']:>7.4f} | "
                  f"{m['predicted_max_error_after_5s_m']:>11.4f} "
                  f"{m['replay_max_error_after_5s_m']:>8.4f} | "
                  f"{r['iterations']:>2}+{m['iterations']:<2} "
                  f"{r['solve_time_s']:>5.1f}+{m['solve_time_s']:<5.1f} "
                  f"{'yes ' if s['converged'] else 'NO  '} | {lqr_rms:>8.4f} {lqr_max:>8.4f}",
                  flush=True)
            s.pop("variants")
            s.update({"rms": {k: v for k, v in r.items() if k != "history"},
                      "minimax": {k: v for k, v in m.items() if k != "history"},
                      "lqr_rms_error_after_5s_m": lqr_rms, "lqr_max_error_after_5s_m": lqr_max})
            rows.append(s)
    if args.json_file:
        with open(args.json_file, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
