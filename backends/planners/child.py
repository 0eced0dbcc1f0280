"""tgc's own searches as planners: each runs as `python -m MODULE DOMAIN PROBLEM ARGS...` in a
child process under tgc's hard limits, writes `plan` where it finds one, and exits
UNSOLVABLE_EXIT where it proves there is none (any other failure is an error)."""

from __future__ import annotations

import sys
from pathlib import Path

from tgc.backends.planners.base import Planner, Result, finish, limits_status
from tgc.backends.planners.runner import run_limited

UNSOLVABLE_EXIT = 11  # as Fast Downward's


class ChildPlanner(Planner):
    module: str
    arguments: tuple[str, ...] = ()

    def unavailable(self) -> str | None:
        return None

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        command = [sys.executable, "-m", self.module, str(domain), str(problem), *self.arguments]
        run = run_limited(command, workdir, timeout, memory_mb)
        plan = workdir / "plan"
        text = plan.read_text() if plan.is_file() else None
        status = limits_status(run, memory_mb)
        if status is None:
            status = "solved" if text is not None else "unsolvable" if run.returncode == UNSOLVABLE_EXIT else "error"
        return finish(run, status, text, [])
