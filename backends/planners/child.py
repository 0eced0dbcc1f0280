"""tgc's own searches as planners: each runs as `python -m MODULE DOMAIN PROBLEM ARGS...` in a
child process under tgc's hard limits, writes `plan` where it finds one, and exits
UNSOLVABLE_EXIT where it proves there is none (any other failure is an error)."""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import Callable

from tgc.backends.planners.base import Planner, Result, finish, limits_status
from tgc.backends.planners.runner import run_limited
from tgc.ir.features import ALL, FLUENT_DISJUNCTIONS

UNSOLVABLE_EXIT = 11  # as Fast Downward's
DECLINED_EXIT = 4  # tgc's reader or grounder declined the problem: its message is the run's


class ChildPlanner(Planner):
    module: str
    needs_grounding = True
    takes = ALL - {FLUENT_DISJUNCTIONS}  # tgc's grounder folds a disjunction into one case, or declines
    arguments: tuple[str, ...] = ()
    expansions_pattern: str | None = None  # where the child logs its expanded nodes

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
        expansions = re.findall(self.expansions_pattern, run.stdout) if self.expansions_pattern else []
        result = finish(run, status, text, expansions)
        if run.returncode == DECLINED_EXIT:  # tgc's own message, from its first line on
            lines = run.stderr.strip().splitlines()
            result.message = "\n".join(lines[next((i for i, x in enumerate(lines) if "error:" in x), 0) :])
        return result


def search_main(search: Callable[..., tuple[list[str] | None, int, str]], with_ir: bool = False) -> int:
    """The child's body: DOMAIN PROBLEM ARGS... from the command line, tgc's grounding, then
    `search(grounded, *ARGS)` (`search(grounded, domain, problem, *ARGS)` `with_ir`), which
    gives a plan, or None with the exit code and why."""
    from tgc.errors import TgcError, read_source
    from tgc.passes.ground import ground
    from tgc.pddl.reader import parse_domain, parse_problem

    domain_file, problem_file, *arguments = sys.argv[1:]
    try:
        domain = parse_domain(read_source(domain_file))
        problem = parse_problem(read_source(problem_file), domain)
        grounded = ground(domain, problem)
    except TgcError as declined:  # what prepare could not foresee: said in one message, no traceback
        print(declined.render(), file=sys.stderr)
        return DECLINED_EXIT
    print(f"grounded: {len(grounded.fluents)} fluents, {len(grounded.actions)} actions", flush=True)
    plan, code, why = search(grounded, *((domain, problem) if with_ir else ()), *arguments)
    if plan is None:
        print(why, file=sys.stderr)
        return code
    Path("plan").write_text("".join(step + "\n" for step in plan))
    return 0
