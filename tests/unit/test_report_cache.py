"""The report's study cache (report.cache): a rerun reads each section back unchanged, and a
damaged or foreign entry is ignored with a one-line notice and recomputed, never trusted."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from report_results import comparable_results

from paradrogue.report import cache
from paradrogue.report.build import build_report


@pytest.fixture
def own_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv(cache.ENV_DIR, str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_the_session_cache_is_not_the_users() -> None:
    """tests/conftest.py points the cache at a temporary directory for the whole run."""
    home = Path.home().resolve()
    assert not cache.cache_dir().resolve().is_relative_to(home / ".cache")


def test_cache_dir_follows_xdg(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(cache.ENV_DIR, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setattr(cache.sys, "platform", "linux")
    assert cache.cache_dir() == tmp_path / "xdg" / "paradrogue"


def test_round_trip_and_key(own_cache: Path) -> None:
    value = {"a": [1.0, 2.5e-300], "b": "x"}
    path = cache.store("sec", True, value, {"seeds": {"s": 1}})
    assert path is not None and path.is_relative_to(own_cache)
    assert cache.load("sec", True, {"seeds": {"s": 1}}) == value
    # another input, quick flag or section is another entry
    assert cache.load("sec", True, {"seeds": {"s": 2}}) is None
    assert cache.load("sec", False, {"seeds": {"s": 1}}) is None
    assert cache.load("other", True, {"seeds": {"s": 1}}) is None
    assert cache.entry_key("sec", True) != cache.entry_key("sec", False)


def _one_notice(err: str, word: str) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("note: ") and word in lines[0], err


def test_damaged_entry_is_ignored(own_cache: Path, capsys: pytest.CaptureFixture) -> None:
    path = cache.store("sec", True, list(range(100)))
    raw = bytearray(path.read_bytes())
    raw[-5] ^= 0xFF  # one flipped byte in the payload
    path.write_bytes(bytes(raw))
    assert cache.load("sec", True) is None
    _one_notice(capsys.readouterr().err, "damaged")
    path.write_bytes(b"\x00garbage")
    assert cache.load("sec", True) is None
    _one_notice(capsys.readouterr().err, "not a paradrogue cache entry")


def test_foreign_entry_is_ignored(own_cache: Path, capsys: pytest.CaptureFixture) -> None:
    """An entry whose header names another key (another version or source) at this path:
    its payload, even a valid one with a matching checksum, is not used."""
    path = cache.store("sec", True, "mine")
    head, _, payload = path.read_bytes().partition(b"\n")
    meta = json.loads(head)
    meta["key"] = "0" * 64
    path.write_bytes(json.dumps(meta).encode() + b"\n" + payload)
    assert cache.load("sec", True) is None
    _one_notice(capsys.readouterr().err, "another version")


def test_rerun_reads_the_sections_back(own_cache: Path) -> None:
    """The second build of the same sections reads both from the cache, and the results
    (all but the timings) are those of the first; without the cache they are recomputed."""
    only = ["power", "forebody"]
    first = build_report(quick=True, only=only, workers=1)
    again = build_report(quick=True, only=only, workers=1)
    fresh = build_report(quick=True, only=only, workers=1, use_cache=False)
    assert [s.from_cache for s in first.sections] == [False, False]
    assert [s.from_cache for s in again.sections] == [True, True]
    assert [s.from_cache for s in fresh.sections] == [False, False]

    assert comparable_results(first) == comparable_results(again) == \
        comparable_results(fresh)
    assert [f.png for s in first.sections for f in s.figures] == \
        [f.png for s in again.sections for f in s.figures]


def test_cli_no_cache_flag(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    from cli_exit import run_cli_captured

    from paradrogue.report import build

    seen = {}

    def fake(**kw):
        seen.update(kw)
        raise SystemExit(0)

    monkeypatch.setattr(build, "build_report", fake)
    run_cli_captured(["report", "--quick", "--no-cache", "--workers", "1", "--out",
                      str(tmp_path / "r")])
    assert seen["use_cache"] is False and seen["workers"] == 1
    run_cli_captured(["report", "--quick", "--out", str(tmp_path / "r")])
    assert seen["use_cache"] is True
