"""LAPKT's best-first width search (BFWS), from the `lapkt` wheel, run as a process.

lapkt grounds through tarski, which runs the `gringo` executable: the clingo wheel does not
provide it, Debian's `gringo` package does (`apt-get install gringo`). Without it the planner
is listed as unavailable, with that reason.
"""

from __future__ import annotations

import importlib.util
import re
import shutil
import sys
from pathlib import Path

from tgc.backends.planners.base import Planner, Result, finish, limits_status
from tgc.backends.planners.runner import run_limited
from tgc.ir.features import ALL, COMPLEX_GOALS, NEGATIVE_GOALS


def _command() -> Path | None:
    found = Path(sys.executable).parent / "lapkt_cmd.py"
    if found.is_file():
        return found
    on_path = shutil.which("lapkt_cmd.py")
    return Path(on_path) if on_path else None


UNREACHABLE = re.compile(r"ReachabilityLPUnsolvable|GOAL NOT REACHABLE")


QUANTIFIERS_AND_CONDITIONAL_EFFECTS = {":existential-preconditions", ":universal-preconditions", ":conditional-effects"}


class Bfws(Planner):
    engine = "LAPKT BFWS (lapkt)"
    optimal = False
    # tarski reads no axioms; LAPKT skips quantified goals and negative goal literals, and its
    # reader fails on some quantified conditions and conditional effects, and on a precondition
    # that is one equality (tests/differential.py)
    takes = (
        ALL - {":derived-predicates", ":equality", COMPLEX_GOALS, NEGATIVE_GOALS} - QUANTIFIERS_AND_CONDITIONAL_EFFECTS
    )
    one_namespace = True  # tarski

    def __init__(self, name: str, search_type: str):
        self.name, self.search_type = name, search_type

    def unavailable(self) -> str | None:
        if importlib.util.find_spec("lapkt") is None or _command() is None:
            return "lapkt is not installed (pip install 'tgc[bfws]')"
        if shutil.which("gringo") is None:
            return "lapkt's grounder needs the gringo executable (Debian: apt-get install gringo)"
        return None

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        command = [
            sys.executable,
            str(_command()),
            "BFWS",
            "-d",
            str(domain),
            "-p",
            str(problem),
            "--plan_file",
            "plan",
            "--search_type",
            self.search_type,
        ]
        run = run_limited(command, workdir, timeout, memory_mb)
        plan = workdir / "plan"
        text = plan.read_text() if plan.is_file() and "PLANNER_EXIT_CODE: SUCCESS" in run.stdout else None
        expanded = re.findall(r"Nodes expanded during search: (\d+)", run.stdout)
        status = limits_status(run, memory_mb)
        if status is None and text is None and UNREACHABLE.search(run.stdout + run.stderr):
            status = "unsolvable"  # tarski's grounder or LAPKT: the goal is unreachable even ignoring deletes
        if status is None:
            status = "solved" if text is not None else "error"
        return finish(run, status, text, expanded)
