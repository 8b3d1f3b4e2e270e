"""Helpers shared by CLI commands: JSON output and atomic file writes."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click
import numpy as np


def to_jsonable(obj: Any) -> Any:
    """Numpy arrays and scalars to plain Python for ``json.dumps``; NaN -> None."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float) and obj != obj:
        return None
    return obj


def comma_list(field: str, text: str, cast: Callable[[str], Any] = float,
               why: str = "must be comma-separated numbers") -> tuple[Any, ...]:
    """The items of the comma-separated ``text`` (blank ones skipped), each through ``cast``;
    an item ``cast`` rejects raises ``InputError(field, text, why)``."""
    from ..errors import InputError

    try:
        return tuple(cast(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise InputError(field, text, why) from None


def echo_json(payload: dict[str, Any]) -> None:
    """Print ``payload`` as indented JSON on stdout."""
    click.echo(json.dumps(to_jsonable(payload), indent=2))


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` only on success, so a
    failure never leaves a half-written file."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix,
                               dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    tmp_path.chmod(0o666 & ~umask)  # mkstemp makes 0600; give the file normal permissions
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


# Options shared by several commands (one definition, one help text).
altitude_ft_option = click.option(
    "--altitude-ft", type=float, default=0.0, show_default=True,
    help="Pressure altitude [ft] (ISA).")
struts_option = click.option(
    "--struts", type=int, default=2, show_default=True,
    help="Strut arms per quadrant: 1, 2 or 3 (Table 3 x 0.68, 1, 1.38).")
links_option = click.option(
    "--links", type=int, default=1, show_default=True,
    help="Rigid hose links (1 = the paper's two-bar pendulum).")
aero_option = click.option(
    "--aero", type=str, default="linear", show_default=True,
    help="Drogue aerodynamics: linear (Eq. 1), table (Fig. 9), fit:PATH (the JSON of "
         "`paradrogue fit DATA --out PATH`) or py:module:function (a model factory).")
