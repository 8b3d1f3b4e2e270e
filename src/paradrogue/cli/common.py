"""Helpers shared by CLI commands: JSON output, comma lists and shared options (atomic writes
and JSON conversion live in :mod:`paradrogue.io`, re-exported here)."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import click

from ..io import atomic_path, to_jsonable  # noqa: F401  (re-exported for the commands)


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
