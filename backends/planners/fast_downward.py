"""Fast Downward (its aliases) and SymK (Fast Downward with symbolic search) through the drivers
that ship in the up-fast-downward and up-symk wheels.

tgc hands the driver the PDDL its own backend wrote: unified-planning's PDDL writer enumerates
every ground atom (unified-planning #689), which costs minutes on full Taskography problems.
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

from tgc.backends.planners.base import Planner, Result, finish, limits_status
from tgc.backends.planners.runner import run_limited

# Fast Downward's driver exit codes (driver/returncodes.py)
UNSOLVABLE = {11, 12}
OUT_OF_MEMORY = {22, 24}
OUT_OF_TIME = {23}
DRIVERS = {"up-fast-downward": ("up_fast_downward", "downward"), "up-symk": ("up_symk", "symk")}


def driver(wheel: str = "up-fast-downward") -> Path | None:
    """A wheel's fast-downward.py, found without importing the wheel's package (which imports
    all of unified_planning, ~0.8 s)."""
    package, folder = DRIVERS[wheel]
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        return None
    path = Path(next(iter(spec.submodule_search_locations))) / folder / "fast-downward.py"
    return path if path.is_file() else None


class FastDownward(Planner):
    """A configuration of a Fast Downward driver: `--alias NAME`, or search options (SymK)."""

    def __init__(
        self, name: str, options: list[str], optimal: bool, anytime: bool = False, wheel: str = "up-fast-downward"
    ):
        self.name, self.options, self.optimal, self.anytime, self.wheel = name, options, optimal, anytime, wheel
        self.engine = {"up-fast-downward": "Fast Downward", "up-symk": "SymK"}[wheel] + f" ({wheel})"

    def unavailable(self) -> str | None:
        return None if driver(self.wheel) else f"{self.wheel} is not installed (pip install {self.wheel})"

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        aliased = self.options[0] == "--alias"
        command = [
            sys.executable,
            str(driver(self.wheel)),
            "--plan-file",
            "plan",
            *(self.options if aliased else []),
            str(domain),
            str(problem),
            *([] if aliased else self.options),
        ]
        run = run_limited(command, workdir, timeout, memory_mb)
        plans = sorted(workdir.glob("plan*"), key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else 0)
        text = plans[-1].read_text() if plans else None  # an anytime search's last plan is its best
        expansions = re.findall(r"Expanded (\d+) state", run.stdout)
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
        return finish(run, status, text, expansions)
