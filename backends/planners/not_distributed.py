"""Planners of the paper that no package tgc can install ships: listed by `tgc planners` with
the reason, never run, so the comparison with the paper keeps their rows honestly empty."""

from __future__ import annotations

from tgc.backends.planners.base import Planner


class NotDistributed(Planner):
    def __init__(self, name: str, engine: str, optimal: bool):
        self.name, self.engine, self.optimal = name, engine, optimal

    def declared(self) -> bool:
        return False

    def unavailable(self) -> str:
        return f"no package of PyPI or Debian ships {self.engine}, nor does up-fast-downward's Fast Downward build"
