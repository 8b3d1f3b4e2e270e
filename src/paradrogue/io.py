"""Files and JSON: atomic writes (nothing half-written is ever left behind) and the
conversion of numpy values to plain JSON. Layer 1: the physics, the results, the campaign
store, the plots and the CLI all write through here."""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError


def to_jsonable(obj: Any) -> Any:
    """Numpy arrays and scalars to plain Python for ``json.dumps``; NaN and +/-inf -> None
    (strict JSON has no token for them: ``json.loads`` of another tool would fail)."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc) or type(exc).__name__


def check_output(field: str, path: str | os.PathLike[str], is_dir: bool = False) -> Path:
    """Check, before any work starts, that ``path`` can be written: a file (``is_dir``
    False) or a directory. The nearest existing ancestor must be a writable directory (a
    temporary file is made and removed there: the check holds as root and on a read-only
    mount, where permission bits do not tell). Nothing is created. Raises
    :class:`paradrogue.errors.InputError` naming ``field`` and the path."""
    p = Path(path).expanduser()
    if str(path) == "":
        raise InputError(field, str(path), "empty path")
    if p.exists():
        if is_dir and not p.is_dir():
            raise InputError(field, str(path), "exists and is not a directory")
        if not is_dir and p.is_dir():
            raise InputError(field, str(path), "is a directory, not a file")
    anc = p if is_dir else p.parent
    anc = anc if str(anc) else Path(".")
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise InputError(field, str(path), f"{anc} is a file, not a directory")
    try:
        with tempfile.TemporaryFile(dir=anc):
            pass
    except OSError as exc:
        raise InputError(field, str(path), f"cannot write in {anc} ({_why(exc)})") from None
    return p


@contextmanager
def atomic_path(path: str | os.PathLike[str], field: str = "output file") -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` only on success, so a
    failure never leaves a half-written file. A path that cannot be written (through a file,
    a read-only place) raises :class:`paradrogue.errors.InputError` naming ``field``."""
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix,
                                   dir=target.parent)
    except OSError as exc:
        raise InputError(field, str(path), f"cannot write there ({_why(exc)})") from None
    os.close(fd)
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    tmp_path.chmod(0o666 & ~umask)  # mkstemp makes 0600; give the file normal permissions
    try:
        try:
            yield tmp_path
            os.replace(tmp_path, target)
        except OSError as exc:  # a full disk, a vanished directory: name the path
            raise InputError(field, str(path), f"cannot write there ({_why(exc)})") from None
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


@contextmanager
def staged_dir(path: str | os.PathLike[str], field: str = "out") -> Iterator[Path]:
    """Yield a temporary directory; on success move every file written there into ``path``
    (created if needed; files already there of other names are kept), on failure remove it:
    an interrupted command never leaves some of its files new and others old or missing."""
    target = Path(path)
    try:
        target.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".staging-", dir=target))
    except OSError as exc:
        raise InputError(field, str(path), f"cannot write there ({_why(exc)})") from None
    try:
        yield tmp
        try:
            for f in sorted(tmp.iterdir()):
                os.replace(f, target / f.name)
        except OSError as exc:
            raise InputError(field, str(path), f"cannot write there ({_why(exc)})") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_json(path: str | os.PathLike[str], payload: Any, indent: int = 2) -> Path:
    """Write ``payload`` (numpy values converted) as JSON, atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(to_jsonable(payload), indent=indent, allow_nan=False))
    return Path(path)


__all__ = ["atomic_path", "check_output", "staged_dir", "to_jsonable", "write_json"]
