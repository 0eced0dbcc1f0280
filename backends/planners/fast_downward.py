"""Fast Downward (its aliases) and SymK (Fast Downward with symbolic search) from the
up-fast-downward and up-symk wheels.

Fast Downward's search gets tgc's own SAS+ translation of the IR (solve_ir, tgc.backends.sas),
made in the planner's forked process under its limits; where tgc's grounder declines, and for
PDDL handed to solve, Fast Downward's translator and search run from one shell, without the
wheel's Python driver (its start-up alone is ~40 ms of a 0.2 s run). tgc never hands it
unified-planning's PDDL, whose writer enumerates every ground atom (unified-planning #689). SymK,
whose build differs, runs through its driver on tgc's PDDL.
"""

from __future__ import annotations

import functools
import gc
import importlib.util
import re
import shlex
import sys
from pathlib import Path
from typing import Callable

from tgc.backends.planners.base import Planner, Result, finish, limits_status
from tgc.backends.planners.runner import Run, run_limited
from tgc.ir.features import ALL

# Fast Downward's exit codes (driver/returncodes.py): 11 is a proof; 12, "unsolved incomplete", is
# one only where the search says it explored the whole state space (else a search's own time
# limit or an incomplete search ended it)
UNSOLVABLE, UNSOLVED_INCOMPLETE = 11, 12
EXPLORED = "Completely explored state space"
INFINITE_BOUND = re.compile(r"BOUND: 2147483647 <")
OUT_OF_MEMORY = {20, 22, 24}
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


@functools.cache
def aliases() -> dict[str, list[str]]:
    """The search options behind each of the up-fast-downward driver's `--alias` names, read
    from the driver's own table (a package loaded under a name of ours, so nothing else named
    `driver` is shadowed)."""
    folder = driver().parent / "driver"
    spec = importlib.util.spec_from_file_location(
        "tgc_fast_downward_driver", folder / "__init__.py", submodule_search_locations=[str(folder)]
    )
    package = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = package
    spec.loader.exec_module(package)
    return importlib.import_module(f"{spec.name}.aliases").ALIASES


def translator(domain: Path, problem: Path) -> list[str]:
    """Fast Downward's translator of the up-fast-downward build, writing output.sas (started
    with -S: it needs only the standard library, and site start-up is a tenth of its run)."""
    build = driver().parent / "builds" / "release" / "bin"
    run = f"import runpy, sys; sys.path.insert(0, {str(build)!r}); "
    run += "runpy.run_module('fast_downward.translate', run_name='__main__')"
    return [sys.executable, "-S", "-c", run, str(domain), str(problem), "--sas-file", "output.sas"]


def search(search_options: list[str]) -> list[str]:
    """The search binary of the up-fast-downward build, reading a SAS+ task on its input."""
    return [
        str(driver().parent / "builds" / "release" / "bin" / "downward"),
        *search_options,
        "--internal-plan-file",
        "plan",
    ]


def translate_and_search(search_options: list[str], domain: Path, problem: Path) -> list[str]:
    """One shell command that runs the translator, then the search on its output, as the
    driver would; the exit code is the failing component's."""
    return [
        "/bin/sh",
        "-c",
        f"{shlex.join(translator(domain, problem))} && exec {shlex.join(search(search_options))} < output.sas",
    ]


def proves_unsolvable(run: Run) -> bool:
    """Whether Fast Downward's (or SymK's) run proved its task unsolvable: by its exit code and,
    for exit 12, its log (SymK's proof is its lower bound grown to infinity, INT_MAX)."""
    if run.returncode == UNSOLVABLE:
        return True
    return run.returncode == UNSOLVED_INCOMPLETE and (EXPLORED in run.stdout or INFINITE_BOUND.search(run.stdout))


class FastDownward(Planner):
    """A configuration of a Fast Downward driver: `--alias NAME`, or search options (SymK)."""

    cost_aware = True  # every configuration here searches on the operators' costs

    def __init__(
        self,
        name: str,
        options: list[str],
        optimal: bool,
        anytime: bool = False,
        wheel: str = "up-fast-downward",
        takes: frozenset[str] = ALL,
    ):
        self.name, self.options, self.optimal, self.anytime, self.wheel = name, options, optimal, anytime, wheel
        self.takes = takes
        self.engine = {"up-fast-downward": "Fast Downward", "up-symk": "SymK"}[wheel] + f" ({wheel})"

    def unavailable(self) -> str | None:
        return None if driver(self.wheel) else f"{self.wheel} is not installed (pip install {self.wheel})"

    @property
    def translates_ir(self) -> bool:
        return self.wheel == "up-fast-downward"

    def search_options(self) -> list[str]:
        return aliases()[self.options[1]] if self.options[0] == "--alias" else self.options

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        if self.translates_ir:
            command = translate_and_search(self.search_options(), domain, problem)
        else:
            command = [sys.executable, str(driver(self.wheel)), "--plan-file", "plan", str(domain), str(problem)]
            command += self.options
        return self.result_of(run_limited(command, workdir, timeout, memory_mb), workdir, memory_mb)

    def solve_ir(self, domain, problem, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        """tgc's own SAS+ translation, then the search; both in the planner's process, under
        its limits. Where tgc cannot translate the problem, Fast Downward's translator runs."""
        run = self.run_ir(domain, problem, workdir, timeout, memory_mb, self.search_options)
        return self.result_of(run, workdir, memory_mb)

    def run_ir(self, domain, problem, workdir: Path, timeout, memory_mb, options: Callable[[], list[str]]) -> Run:
        """The run of solve_ir, with the search options `options()` gives once the task is
        translated (a search that stops itself in time can be told the time left then)."""

        def prepare():
            from tgc.backends.sas import translate

            gc.disable()  # the process execs the search next; collecting cycles slows grounding by a fifth

            task = translate(domain, problem)
            if task is None:
                from tgc.backends.pddl import write_pddl

                return translate_and_search(options(), *write_pddl(domain, problem, workdir)), None
            (workdir / "output.sas").write_text(task)
            return search(options()), workdir / "output.sas"

        return run_limited(prepare, workdir, timeout, memory_mb)

    def result_of(self, run: Run, workdir: Path, memory_mb: int | None) -> Result:
        """The Result of a run in `workdir`: its status, its best complete plan, its expansions."""
        plans = sorted(workdir.glob("plan*"), key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else 0)
        complete = (text for text in map(Path.read_text, reversed(plans)) if "; cost = " in text)  # not cut off
        text = next(complete, None)  # an anytime search's last plan is its best
        expansions = re.findall(r"Expanded (\d+) state", run.stdout)
        status = limits_status(run, memory_mb)
        if status == "timeout" and self.anytime and text is not None:
            status = "solved"  # the best plan found within the limit
        if status is None:
            if text is not None:
                status = "solved"
            elif proves_unsolvable(run):
                status = "unsolvable"
            elif run.returncode in OUT_OF_MEMORY:
                status = "memout"
            elif run.returncode in OUT_OF_TIME:
                status = "timeout"
            else:
                status = "error"
        return finish(run, status, text, expansions)
