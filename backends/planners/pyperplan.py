"""pyperplan (the package up-pyperplan ships), run as a process under tgc's limits.

pyperplan reads STRIPS with typing only, so tgc compiles negative preconditions and equality
away first (tgc.passes.positive) — the step unified-planning's pyperplan engines ask of their
users. pyperplan ignores UP's timeout; here the process is killed like any other planner.
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

from tgc.backends.planners.base import Planner, Result, finish, limits_status
from tgc.backends.planners.runner import run_limited


class Pyperplan(Planner):
    engine = "pyperplan (up-pyperplan)"

    def __init__(self, name: str, search: str, heuristic: str, optimal: bool):
        self.name, self.search, self.heuristic, self.optimal = name, search, heuristic, optimal

    def unavailable(self) -> str | None:
        return (
            None if importlib.util.find_spec("pyperplan") else "pyperplan is not installed (pip install up-pyperplan)"
        )

    def prepare(self, domain, problem):
        from tgc.passes.positive import positive

        return positive(domain, problem)

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        command = [
            sys.executable,
            "-m",
            "pyperplan",
            "-s",
            self.search,
            "-H",
            self.heuristic,
            str(domain),
            str(problem),
        ]
        run = run_limited(command, workdir, timeout, memory_mb)
        solution = Path(str(problem) + ".soln")
        text = solution.read_text() if solution.is_file() else None
        expanded = re.findall(r"(\d+) Nodes expanded", run.stdout + run.stderr)
        status = limits_status(run, memory_mb)
        if status is None:
            if text is not None:
                status = "solved"
            elif "No solution could be found" in run.stdout + run.stderr:
                status = "unsolvable"
            else:
                status = "error"
        return finish(run, status, text, expanded)
