"""Fast Downward (and its aliases) through the driver that ships in up-fast-downward.

tgc hands the driver the PDDL its own backend wrote: unified-planning's PDDL writer enumerates
every ground atom (unified-planning #689), which costs minutes on full Taskography problems.
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

from tgc.backends.planners.base import Planner, Result, limits_status
from tgc.backends.planners.runner import run_limited

# Fast Downward's driver exit codes (driver/returncodes.py)
UNSOLVABLE = {11, 12}
OUT_OF_MEMORY = {22, 24}
OUT_OF_TIME = {23}


def driver() -> Path | None:
    """The driver script, found without importing up_fast_downward (which imports all of
    unified_planning, ~0.8 s)."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    path = Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"
    return path if path.is_file() else None


class FastDownward(Planner):
    engine = "Fast Downward (up-fast-downward)"

    def __init__(self, name: str, alias: str, optimal: bool, anytime: bool = False):
        self.name, self.alias, self.optimal, self.anytime = name, alias, optimal, anytime

    def unavailable(self) -> str | None:
        return None if driver() else "up-fast-downward is not installed (pip install up-fast-downward)"

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        command = [
            sys.executable,
            str(driver()),
            "--plan-file",
            "plan",
            "--alias",
            self.alias,
            str(domain),
            str(problem),
        ]
        run = run_limited(command, workdir, timeout, memory_mb)
        plans = sorted(workdir.glob("plan*"), key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else 0)
        text = plans[-1].read_text() if plans else None  # an anytime search's last plan is its best
        expansions = [int(n) for n in re.findall(r"Expanded (\d+) state", run.stdout)]
        status = limits_status(run, memory_mb)
        if status == "timeout" and self.anytime and text is not None:
            status = "solved"  # the best plan found within the limit
        if status is None:
            if text is not None:
                status = "solved"
            elif run.returncode in UNSOLVABLE:
                status = "unsolvable"
            elif run.returncode in OUT_OF_MEMORY:
                status = "memout"
            elif run.returncode in OUT_OF_TIME:
                status = "timeout"
            else:
                status = "error"
        return Result(
            status,
            text if status in ("solved", "timeout") else None,
            run.wall,
            expansions[-1] if expansions else None,
            run.tail() if status == "error" else "",
        )
