"""The optional-path kernels compiled ahead, in a process of their own, on an empty numba cache.

The report's late sections (the physics options and the contact, among others) are the
first to need the kernels with the optional paths (``chain.rhs_kernel_full`` and the run
loops over it: ``integrate._run_loop_full``, ``integrate._rhs_entry_full``, the compiled
regulator's ``control.regulator.LOOPS[1]``). With an empty numba cache the first pool worker
to reach one compiles it (30-40 s) while the other worker waits for that compile
(``paradrogue.compile_lock``) with nothing else left to do: a core idle for as long. The
full report starts :func:`start` beside its sections instead: one more process that runs a
few 0.2 s simulations needing those kernels, so that they are compiled (and cached) while
the early sections keep both cores busy; the late sections load them. Nothing changes in
what is compiled or in any result, only when and by whom; with the kernels cached nothing
is started. Measured (benchmarks/README.md, "The report's front door"): from an empty numba
cache the full report keeps its two cores 6-7 % busier (18-25 s shorter at the same CPU
time); the quick report, which needs few of these kernels, does not start it (9 s slower
with it, interleaved).
"""

from __future__ import annotations

import os
import subprocess
import sys
from typing import Any

# short runs whose kernels are the optional-path ones (scenario, changes): an elastic hose
# under the compiled regulator, and under a Python-side controller (MPC)
RUNS: tuple[tuple[str, dict], ...] = (
    ("worst-case", {"hose": {"axial_stiffness_N": 2.0e6},
                    "controller": {"design": "lqr-paper"}}),
    ("worst-case", {"hose": {"axial_stiffness_N": 2.0e6}, "controller": {"design": "mpc"}}),
)
DURATION_S = 0.2


def kernels() -> list[Any]:
    """The dispatchers the warm-up compiles (their cache entries tell whether it is due)."""
    from ..control import regulator
    from ..dynamics import integrate

    return [integrate._run_loop_full, integrate._rhs_entry_full, regulator.LOOPS[1]]


def needed() -> bool:
    """Whether some of :func:`kernels` has no numba cache entry yet."""
    from ..compile_lock import cache_index_path

    indexes = [cache_index_path(k) for k in kernels()]
    return not all(p is not None and os.path.exists(p) for p in indexes)


def run() -> None:
    """The warm-up's runs (:data:`RUNS`, each :data:`DURATION_S` long), in this process."""
    from ..scenarios.run import prepare, resolve_scenario, simulate_prepared

    for case, changes in RUNS:
        sc = resolve_scenario(case).with_changes({**changes, "run": {"duration_s": DURATION_S}})
        simulate_prepared(prepare(sc, 1))


def start() -> subprocess.Popen | None:
    """The warm-up in a process of its own when :func:`needed` (else None), its output
    discarded: a failure there only means the late sections compile the kernels themselves."""
    if not needed():
        return None
    return subprocess.Popen([sys.executable, "-c", "from paradrogue.report.warmup import run; "
                             "run()"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env=dict(os.environ, OPENBLAS_NUM_THREADS="1",
                                     OMP_NUM_THREADS="1"))


def stop(proc: subprocess.Popen | None) -> None:
    """End the warm-up: it has long finished when the report does; if not, it is stopped
    (numba writes a cache entry whole or not at all)."""
    if proc is None:
        return
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


__all__ = ["RUNS", "DURATION_S", "kernels", "needed", "run", "start", "stop"]
