"""The clairvoyant bound's cost per 20 s run, before and after a change (docs/closed_loop.md,
"The clairvoyant bound"): each case and seed solved by two source trees in fresh processes,
interleaved (A, B, B, A, ...) so that a busy machine slows both alike; prints per case the CPU
time (the process's own, what a loaded machine does not inflate) and the wall time of each,
their ratios against the 3x target, and the replayed RMS / max of both (the same optimum
within the replay tolerance, ``tol`` = 10 %, is required).

    PYTHONPATH=src python benchmarks/bound_speed.py --before /path/to/old/checkout
    PYTHONPATH=src python benchmarks/bound_speed.py --before OLD --cases worst-case --seeds 1,2

``--before`` is a checkout of the old version (its ``src`` is put on the child's path); the
current tree is ``--after`` (default: this checkout). The worst case solves both variants
(the QP, then the minimax LP from it, as the report does); the other cases the QP only.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

TARGET = 3.0
TOL = 0.10
_CHILD = r"""
import json, sys, time
from paradrogue.studies.station_keeping import case_scenario
from paradrogue.studies.bound import bound_summary
case, seed, minimax = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
sc = case_scenario(case)
bound_summary(sc, seed, minimax=False, max_iterations=1)  # load the compiled kernels
c, w = time.process_time(), time.perf_counter()
s = bound_summary(sc, seed, minimax=minimax)
print(json.dumps({"cpu_s": time.process_time() - c, "wall_s": time.perf_counter() - w,
                  "rms": s["rms_error_after_5s_m"], "max": s["max_error_after_5s_m"],
                  "iterations": s["iterations"], "converged": s["converged"]}))
"""


def _run(tree: Path, case: str, seed: int, minimax: bool) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    p = subprocess.run([sys.executable, "-c", _CHILD, case, str(seed), "1" if minimax else "0"],
                       env=env, capture_output=True, text=True)
    if p.returncode != 0:  # the tree failed on this case: its last error line, no figures
        lines = p.stderr.strip().splitlines() or [f"exit status {p.returncode}"]
        return {"error": lines[-1]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, type=Path, help="checkout of the old version")
    ap.add_argument("--after", type=Path, default=Path(__file__).resolve().parents[1])
    ap.add_argument("--cases", default="worst-case,worst-case-15,bandwidth-50,bandwidth-25,"
                    "bandwidth-10")
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--json", dest="json_file", default=None)
    args = ap.parse_args()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average at the start: {load:.1f} on {os.cpu_count()} CPUs")
    hdr = (f"{'case':<14}{'seed':>5} | {'CPU before':>10} {'after':>7} {'ratio':>6} | "
           f"{'wall before':>11} {'after':>7} {'ratio':>6} | {'RMS before':>10} {'after':>9} | "
           f"{'max before':>10} {'after':>9} | ok")
    print(hdr)
    print("-" * len(hdr))
    rows, ok_all, flip = [], True, False
    for case in args.cases.split(","):
        for seed in (int(s) for s in args.seeds.split(",")):
            mm = case == "worst-case"
            order = ("after", "before") if flip else ("before", "after")
            flip = not flip
            r = {k: _run(args.before if k == "before" else args.after, case, seed, mm)
                 for k in order}
            b, a = r["before"], r["after"]
            if "error" in b or "error" in a:
                for k in ("before", "after"):
                    if "error" in r[k]:
                        print(f"{case:<14}{seed:>5} | {k} failed: {r[k]['error']}")
                ok_all = False
                continue
            same = all(abs(a[k] - b[k]) <= TOL * b[k] for k in ("rms", "max"))
            ratio = b["cpu_s"] / a["cpu_s"]
            ok = same and ratio >= TARGET
            ok_all &= ok
            print(f"{case:<14}{seed:>5} | {b['cpu_s']:>10.2f} {a['cpu_s']:>7.2f} {ratio:>5.2f}x | "
                  f"{b['wall_s']:>11.1f} {a['wall_s']:>7.1f} {b['wall_s'] / a['wall_s']:>5.2f}x | "
                  f"{b['rms']:>10.5f} {a['rms']:>9.5f} | {b['max']:>10.5f} {a['max']:>9.5f} | "
                  f"{'yes' if ok else 'NO'}")
            rows.append({"case": case, "seed": seed, "before": b, "after": a,
                         "cpu_ratio": ratio, "same_optimum": same})
    tot_b = sum(x["before"]["cpu_s"] for x in rows)
    tot_a = sum(x["after"]["cpu_s"] for x in rows)
    print(f"total CPU {tot_b:.1f} s -> {tot_a:.1f} s: {tot_b / tot_a:.2f}x (target >= "
          f"{TARGET:g}x, replayed RMS and max within {100 * TOL:g} %)")
    if args.json_file:
        Path(args.json_file).write_text(json.dumps(rows, indent=2))
    return 0 if ok_all else 1


if __name__ == "__main__":
    raise SystemExit(main())
