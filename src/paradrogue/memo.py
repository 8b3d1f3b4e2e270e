"""Bounded memoisation of pure functions of hashable inputs: the seed-independent pieces a
campaign recomputes for every run otherwise (flight condition, Dryden parameters and
filters, initial state, forebody model; benchmarks/README.md "(1p) Preparation")."""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any


class BoundedCache:
    """At most ``maxsize`` entries, all dropped when it is full (the inputs a process sees
    are few; the bound only keeps a long sweep from growing it without limit)."""

    def __init__(self, maxsize: int) -> None:
        self.maxsize = int(maxsize)
        self._d: dict = {}

    def __len__(self) -> int:
        return len(self._d)

    def clear(self) -> None:
        self._d.clear()

    def get(self, key: Hashable) -> Any:
        """The value stored under ``key``, else None."""
        return self._d.get(key)

    def put(self, key: Hashable, value: Any) -> None:
        """Store ``value`` under ``key`` (all entries dropped first when full)."""
        if key not in self._d and len(self._d) >= self.maxsize:
            self._d.clear()
        self._d[key] = value

    def get_or_make(self, key: Hashable, make: Callable[[], Any]) -> Any:
        """The value stored under ``key``, else ``make()`` stored there. An unhashable
        ``key`` (e.g. a list among the inputs) is not cached: ``make()`` is returned, or
        raises its own error for the bad input."""
        try:
            hit = self._d.get(key)
        except TypeError:
            return make()
        if hit is None:
            hit = make()
            self.put(key, hit)
        return hit


__all__ = ["BoundedCache"]
