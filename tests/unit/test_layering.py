"""Verifies the package's layering (docs/interfaces.md): every module imports only modules of
its own layer or below, and there are no import cycles between modules.

Layers, bottom up:
1. foundations: units, frames, atmosphere, paper, errors, io, protocols, plugins, flowfield,
   progress, resources, locks, figure_io (matplotlib's new figure and atomic save),
   compile_lock
2. physics models: aero, mass, disturbances, dynamics, control, estimation (dynamics knows
   nothing of control, disturbances, estimation or studies: a controller reaches the loop by
   a protocol, a wind source as a record or the compiled closed form of flowfield)
3. scenarios, metrics, results, capture, hose_loads
4. studies, campaign
5. the public API (api, __init__), report, plots, viz, cli (viz imports none of the others)
"""

from __future__ import annotations

import ast
import re
from functools import cache
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "src" / "paradrogue"

LAYER = {
    "units": 1, "frames": 1, "atmosphere": 1, "paper": 1, "errors": 1, "io": 1, "memo": 1,
    "protocols": 1, "plugins": 1, "flowfield": 1, "progress": 1, "resources": 1, "locks": 1,
    "figure_io": 1, "compile_lock": 1,
    "aero": 2, "mass": 2, "disturbances": 2, "dynamics": 2, "control": 2, "estimation": 2,
    "scenarios": 3, "metrics": 3, "results": 3, "capture": 3, "hose_loads": 3,
    "studies": 4, "campaign": 4,
    "api": 5, "__init__": 5, "report": 5, "plots": 5, "viz": 5, "cli": 5, "fmu": 5,
}
# within layer 2, what each package may not import
FORBIDDEN_SAME_LAYER = {"dynamics": {"control", "estimation", "disturbances"},
                        "aero": {"dynamics", "control", "estimation", "disturbances"},
                        "mass": {"dynamics", "control", "estimation", "disturbances"},
                        "disturbances": {"dynamics", "control", "estimation"},
                        # the 3-D viewer is drawn from the results; the figures, the report,
                        # the CLI and the API use it, not the other way round
                        "viz": {"plots", "report", "cli", "api"}}


def _modules() -> dict[str, Path]:
    out = {}
    for f in PKG.rglob("*.py"):
        rel = f.relative_to(PKG).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__" and len(parts) > 1:
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


@cache
def _tree(path: Path) -> ast.Module:
    """The module's syntax tree, parsed once for every check of this file."""
    return ast.parse(path.read_text())


@cache
def _imports(name: str, path: Path, top_level_only: bool) -> frozenset[str]:
    """Absolute names of the package modules ``name`` imports (lazy imports inside
    functions included unless ``top_level_only``; imports under ``if TYPE_CHECKING:``
    count like any other: an annotation is a dependency too)."""
    tree = _tree(path)
    pkg = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = set()
    nodes = tree.body if top_level_only else ast.walk(tree)
    for node in nodes:
        if isinstance(node, ast.ImportFrom) and node.level > 0:
            base = pkg[:len(pkg) - node.level + 1]
            mod = ".".join(base + ([node.module] if node.module else []))
            if mod:
                found.add(mod)
            for a in node.names:
                found.add(f"{mod}.{a.name}" if mod else a.name)
        elif isinstance(node, ast.ImportFrom) and node.module and \
                node.module.startswith("paradrogue"):
            found.add(node.module.removeprefix("paradrogue").lstrip("."))
    return frozenset(found)


def _top(mod: str) -> str:
    return mod.split(".")[0] if mod else "__init__"


def test_no_import_from_a_higher_layer():
    mods = _modules()
    bad = []
    for name, path in mods.items():
        me = _top(name) if name else "__init__"
        lay = LAYER[me]
        for imp in _imports(name, path, top_level_only=False):
            target = _top(imp)
            if target not in LAYER or target == me:
                continue
            if LAYER[target] > lay or target in FORBIDDEN_SAME_LAYER.get(me, ()):
                bad.append(f"{name} imports {imp}")
    assert not bad, "layer violations:\n" + "\n".join(sorted(bad))


def test_no_import_cycles_between_modules():
    mods = _modules()
    graph = {}
    for name, path in mods.items():
        deps = set()
        for imp in _imports(name, path, top_level_only=False):
            while imp and imp not in mods:
                imp = imp.rpartition(".")[0]
            if imp and imp != name and not name.startswith(imp + ".") and \
                    not imp.startswith(name + ".") if name else False:
                deps.add(imp)
        graph[name] = deps
    cycles = []
    state: dict[str, int] = {}

    def visit(n, stack):
        state[n] = 1
        stack.append(n)
        for d in graph.get(n, ()):
            if state.get(d) == 1:
                cycles.append(" -> ".join(stack[stack.index(d):] + [d]))
            elif state.get(d) is None:
                visit(d, stack)
        stack.pop()
        state[n] = 2

    for n in graph:
        if state.get(n) is None:
            visit(n, [])
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_one_home_for_rotations_and_gravity():
    """Quaternion helpers live in frames.py only; standard gravity is written in units.py
    only (every other module takes it from there)."""
    quat_def = re.compile(r"^def (_?q(uat)?_?(mul|exp|log|conj)\w*)\(", re.M)
    bad = []
    for f in PKG.rglob("*.py"):
        text = f.read_text()
        if f.name != "frames.py" and quat_def.search(text):
            bad.append(f"{f.relative_to(PKG)}: {quat_def.search(text).group(1)}")
        if f.name != "units.py" and "9.80665" in text:
            bad.append(f"{f.relative_to(PKG)}: 9.80665")
    assert not bad, bad


# the state vector and its copies (x, xs, x0, xdot, x_eq, x_nom, ...)
_STATE_NAME = re.compile(r"^(x|xs|xdot|x\d|x_\w+)$")
# at most this many reads of link i's rates as the w_link block's start plus 2 * i (rhs_kernel,
# three places; to be read through state.i_w_link when that kernel is next rewritten)
_RATE_STRIDE_KNOWN: dict[str, int] = {}  # none: every stride goes through the layout


def _state_offsets(tree: ast.AST) -> list[str]:
    """Subscripts of a state-named array whose index multiplies by an integer constant
    >= 2: a hand-written stride (``x[4 * i + k]``, ``x[iw + 2 * i]``, ``x[6 * n + 7]``)."""
    out = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name)
                and _STATE_NAME.match(node.value.id)):
            continue
        for sub in ast.walk(node.slice):
            if isinstance(sub, ast.BinOp) and isinstance(sub.op, ast.Mult) and any(
                    isinstance(o, ast.Constant) and type(o.value) is int and o.value >= 2
                    for o in (sub.left, sub.right)):
                out.append(f"line {node.lineno}: {ast.unparse(node)}")
                break
    return out


def test_no_hand_written_state_offsets():
    """Every module reads the state vector through the layout (dynamics/state.py: the
    compiled index functions, ``StateLayout``'s slices), never through a hand-written
    stride; state.py itself is the one place that writes them."""
    bad = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG).as_posix()
        if rel == "dynamics/state.py":
            continue
        found = _state_offsets(_tree(f))
        if len(found) > _RATE_STRIDE_KNOWN.get(rel, 0) or any("2 * i" not in h for h in found):
            bad += [f"{rel} {h}" for h in found]
    assert not bad, bad


def test_the_offset_check_sees_every_form():
    """The check above flags the forms a stride takes (not vacuous)."""
    for src in ("x[4 * i + k]", "xs[iw + 2 * i]", "x_nom[6 * n + 7]", "x[:, i * 4:i * 4 + 4]"):
        assert _state_offsets(ast.parse(src)), src
    for src in ("x[iq + k]", "x[i_w_link(n, i)]", "y[4 * i]", "x[lay.u_act]"):
        assert not _state_offsets(ast.parse(src)), src


def test_kernels_index_the_state_through_its_layout():
    """The compiled loop and the compiled law read x through the layout's index functions
    (dynamics/state.py), not through hand-written `4 * n + 4`-style offsets."""
    pat = re.compile(r"\b[2-9] \* \(?n\b")
    bad = [f"{f}: {m.group(0)}" for f in ("dynamics/chain.py", "dynamics/integrate.py",
                                          "control/regulator.py", "estimation/loop_filter.py")
           for m in pat.finditer((PKG / f).read_text())]
    assert not bad, bad
