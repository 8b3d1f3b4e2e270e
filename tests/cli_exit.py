"""Shared by the CLI tests: run ``paradrogue`` in-process and return its exit code."""

from __future__ import annotations

import contextlib
import io

from paradrogue.cli import main


def run_cli(args: list[str]) -> int:
    """``main(args)``; the exit code of its SystemExit (0 if it returns)."""
    try:
        main(args)
    except SystemExit as exc:
        return int(exc.code or 0)
    return 0


def run_cli_captured(args: list[str]) -> tuple[int, str, str]:
    """:func:`run_cli` with stdout and stderr captured: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = run_cli(args)
    return code, out.getvalue(), err.getvalue()
